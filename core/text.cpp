#include "core/text.h"

#include <fstream>
#include <sstream>

#include "core/input_error.h"

namespace ebba {

std::string readWholeFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open the " + what);
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "cannot read the " + what);
  return s.str();
}

}  // namespace ebba

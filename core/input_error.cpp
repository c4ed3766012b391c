#include "core/input_error.h"

namespace ebba {
namespace {
std::string compose(const std::string& file, int line, const std::string& reason) {
  std::string s;
  if (!file.empty()) {
    s = file;
    if (line > 0) s += ":" + std::to_string(line);
    s += ": ";
  }
  return s + reason;
}
}  // namespace

InputError::InputError(const std::string& file, int line, const std::string& reason)
    : std::runtime_error(compose(file, line, reason)), file_(file), line_(line), reason_(reason) {}

InputError::InputError(const std::string& reason) : InputError("", 0, reason) {}

}  // namespace ebba

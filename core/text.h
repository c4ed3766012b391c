// Text: joining lists for messages and command lines, and reading a whole file, the one place
// for each.
#pragma once

#include <string>
#include <type_traits>

namespace ebba {

// The items of `items` (strings, or integers written in decimal) with `sep` between them;
// `empty` when there is none.
template <typename Range>
std::string joinText(const Range& items, const std::string& sep = ", ",
                     const std::string& empty = "") {
  std::string s;
  bool first = true;
  for (const auto& item : items) {
    if (!first) s += sep;
    first = false;
    if constexpr (std::is_arithmetic_v<std::decay_t<decltype(item)>>) {
      s += std::to_string(item);
    } else {
      s += item;
    }
  }
  return first ? empty : s;
}

// The whole content of the file `path`, bytes as they are. Throws InputError naming the file
// ("cannot open the <what>") if it cannot be read.
std::string readWholeFile(const std::string& path, const std::string& what = "file");

}  // namespace ebba

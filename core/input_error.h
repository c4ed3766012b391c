// InputError: the one exception type for bad user input (files, fields, values). Its message
// always names the file and, where known, the line and the field, so the CLI and the GUI can
// show it as it is.
#pragma once

#include <stdexcept>
#include <string>

namespace ebba {

class InputError : public std::runtime_error {
 public:
  // file may be empty (e.g. a command-line value); line <= 0 means unknown.
  InputError(const std::string& file, int line, const std::string& reason);
  explicit InputError(const std::string& reason);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  int line_ = 0;
  std::string reason_;
};

}  // namespace ebba

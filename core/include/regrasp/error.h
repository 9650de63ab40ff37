#pragma once
// Errors raised at load and validation boundaries.
#include <stdexcept>
#include <string>

namespace regrasp {

/// A bad input: names the file, the line when known (0 otherwise) and what is wrong.
class LoadError : public std::runtime_error {
public:
  LoadError(std::string file, int line, const std::string& what)
      : std::runtime_error(format(file, line, what)), file_(std::move(file)), line_(line), reason_(what) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& reason() const { return reason_; }

private:
  static std::string format(const std::string& file, int line, const std::string& what) {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    return s + ": " + what;
  }
  std::string file_;
  int line_;
  std::string reason_;
};

}  // namespace regrasp

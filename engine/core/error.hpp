#pragma once
// The three kinds of failure: bad input throws InputError (with file and line where there is
// one), a broken invariant is an assertion, and the command line maps both to exit codes.

#include <stdexcept>
#include <string>

namespace olp {

/// Bad input from a user: a file that does not parse, an argument out of range.
/// what() reads "FILE:LINE: message", "FILE: message" or "message".
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::string message);
  InputError(std::string file, int line, std::string message);

  const std::string& file() const { return file_; }
  int line() const { return line_; }           ///< 0 where the error has no line
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_ = 0;
  std::string message_;
};

}  // namespace olp

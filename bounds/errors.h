#pragma once
/// @file
/// Exceptions for bad user input and usage. Mathematical outcomes are never exceptions: they are
/// verdicts (bounds/verdict.h). `main` maps UsageError to exit 64, InputError to 65, OutputError
/// to 73 and any other std::exception to 70.

#include <stdexcept>
#include <string>

namespace fbv::bounds {

/// A command line that cannot be run (unknown option, malformed vector, wrong dimension).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An input file that cannot be used. what() reads "FILE:LINE:COL: message" where known.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, int line, int col, const std::string& message)
      : std::runtime_error(Format(file, line, col, message)),
        file_(file), line_(line), col_(col) {}
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int col() const { return col_; }

 private:
  static std::string Format(const std::string& file, int line, int col, const std::string& m) {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    if (col > 0) s += ":" + std::to_string(col);
    return s + ": " + m;
  }
  std::string file_;
  int line_ = 0;
  int col_ = 0;
};

/// An output file that cannot be created or written. what() names the path and the reason.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A run stopped on request (bounds::Progress::Options::cancel returned true), e.g. Ctrl-C in the
/// Python module. Nothing is certified: the run has no result.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

}  // namespace fbv::bounds

// Errors at the edges (files, command line, drivers). The hot path never throws: it reports
// through status flags in Data; exceptions are for setup and input parsing only.
#pragma once

#include <stdexcept>
#include <string>

namespace hapticd {

// Where in an input something went wrong. line/column are 1-based; 0 means unknown.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;

  std::string str() const;  // "file:line:column", or as much of it as is known
};

// Bad input from a user: a file, an option, a stream. Maps to exit code 2.
class InputError : public std::runtime_error {
 public:
  InputError(SourceLocation where, const std::string& what);
  explicit InputError(const std::string& what);
  const SourceLocation& where() const { return where_; }

 private:
  SourceLocation where_;
};

// Failure while running (a device vanished, a write failed). Maps to exit code 1.
class RuntimeFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Process exit codes, documented in the README.
enum ExitCode : int { kExitOk = 0, kExitRuntimeFailure = 1, kExitBadInput = 2 };

}  // namespace hapticd

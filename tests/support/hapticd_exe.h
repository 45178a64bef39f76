// The hapticd binary under test, for every test that runs it: the path CMake built it at, or
// $HAPTICD_EXE when set (to test another binary). Link hapticd_test_cli (hapticd_test(... CLI)).
#pragma once

#include <string>

namespace hapticd::test {

std::string hapticd_exe();

// Runs `cmd` through the shell and returns its stdout (whole); `status` is pclose's (wait status).
std::string run_command(const std::string& cmd, int& status);

// `hapticd ARGS` through the shell (ARGS as written there), stdout and stderr together in `output`;
// exit_code is the process's exit code, -1 when a signal ended it.
struct HapticdResult {
  int exit_code = -1;
  std::string output;
};
HapticdResult run_hapticd(const std::string& args);

}  // namespace hapticd::test

// The hapticd binary under test, for every test that runs it: $HAPTICD_EXE when set (ctest sets it,
// cmake/Testing.cmake), else the path CMake built it at. Link hapticd_test_cli (hapticd_test(... CLI)).
#pragma once

#include <string>

namespace hapticd::test {

std::string hapticd_exe();

}  // namespace hapticd::test

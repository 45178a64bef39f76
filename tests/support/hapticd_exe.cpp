#include "tests/support/hapticd_exe.h"

#include <cstdlib>

namespace hapticd::test {

std::string hapticd_exe() {
  const char* env = std::getenv("HAPTICD_EXE");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(HAPTICD_EXE_PATH);
}

}  // namespace hapticd::test

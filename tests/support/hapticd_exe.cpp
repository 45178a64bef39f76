#include "tests/support/hapticd_exe.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>

namespace hapticd::test {

std::string hapticd_exe() {
  const char* env = std::getenv("HAPTICD_EXE");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(HAPTICD_EXE_PATH);
}

std::string run_command(const std::string& cmd, int& status) {
  std::string out;
  status = -1;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return out;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  status = pclose(p);
  return out;
}

HapticdResult run_hapticd(const std::string& args) {
  HapticdResult r;
  int status = -1;
  r.output = run_command(hapticd_exe() + " " + args + " 2>&1", status);
  r.exit_code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace hapticd::test

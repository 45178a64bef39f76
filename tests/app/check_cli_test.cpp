// `hapticd check` as a user runs it: exit codes and messages (file:line:column and the key).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <string>

#include "tests/support/hapticd_exe.h"

namespace {

struct CheckRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

CheckRun run_check(const std::string& scene) {
  const std::string cmd = hapticd::test::hapticd_exe() + " check " + scene + " 2>&1";
  CheckRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

using testing::HasSubstr;

TEST(CheckCli, ValidScenesExitZeroWithASummary) {
  const CheckRun demo = run_check("scenes/demo.yaml");
  EXPECT_EQ(demo.exit_code, 0) << demo.output;
  EXPECT_THAT(demo.output, HasSubstr("5120 triangles"));
  EXPECT_THAT(demo.output, HasSubstr("1000 Hz"));
  EXPECT_EQ(run_check("scenes/tests/minimal.yaml").exit_code, 0);
}

TEST(CheckCli, TypoedKey) {
  const CheckRun r = run_check("scenes/tests/typo_key.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("scenes/tests/typo_key.yaml:8:7: error: key 'stifness': unknown key"));
  EXPECT_THAT(r.output, HasSubstr("did you mean 'stiffness'?"));
}

TEST(CheckCli, WrongType) {
  const CheckRun r = run_check("scenes/tests/wrong_type.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(
      r.output,
      HasSubstr(
          "scenes/tests/wrong_type.yaml:6:38: error: key 'radius': expected a number in (0, 1000] (m), got 'big'"));
}

TEST(CheckCli, NegativeMass) {
  const CheckRun r = run_check("scenes/tests/negative_mass.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(
      r.output,
      HasSubstr("scenes/tests/negative_mass.yaml:8:13: error: key 'mass': expected a number > 0 (kg), got '-0.5'"));
}

TEST(CheckCli, ManyErrorsAreAllPrinted) {
  const CheckRun r = run_check("scenes/tests/many_errors.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("14 errors"));
}

TEST(CheckCli, MissingFileAndUsage) {
  const CheckRun r = run_check("scenes/tests/does_not_exist.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("does_not_exist.yaml: error: cannot open scene file"));
  EXPECT_EQ(run_check("").exit_code, 2);  // SCENE is required
}

}  // namespace

// `hapticd bench render` smoke run: one JSON line with the keys, on the bench scene.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

#include "tests/support/hapticd_exe.h"

namespace {

std::string run(const std::string& cmd, int& status) { return hapticd::test::run_command(cmd, status); }

TEST(BenchRenderCli, PrintsOneJsonLineWithTheFigures) {
  const std::string exe = hapticd::test::hapticd_exe();  // cwd is the source dir
  int status = -1;
  const std::string out = run(exe + " bench render --ticks 300 --warmup 10", status);
  ASSERT_EQ(status, 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["scene"], "bench_render");
  EXPECT_EQ(j["fingertips"], 5);
  EXPECT_GE(j["colliders"].get<int>(), 10);
  EXPECT_GE(j["triangles"].get<int>(), 5000);
  EXPECT_GT(j["us_per_tick_median"].get<double>(), 0.0);
  EXPECT_GE(j["us_per_tick_p99"].get<double>(), j["us_per_tick_median"].get<double>());
  EXPECT_GT(j["contacts_per_tick"].get<double>(), 1.0);
}

TEST(BenchRenderCli, SceneWithoutScriptIsBadInput) {
  const std::string exe = hapticd::test::hapticd_exe();  // cwd is the source dir
  int status = -1;
  run(exe + " bench render --scene scenes/tests/minimal.yaml 2>/dev/null", status);
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

}  // namespace

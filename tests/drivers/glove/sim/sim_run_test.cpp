// `hapticd run --glove sim` as a user runs it: offline runs are bit-for-bit repeatable (the loop's tick
// drives the glove's time, not the wall clock) and the seed changes the noise.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "drivers/glove/replay/glove_log.h"
#include "tests/support/files.h"
#include "tests/support/hapticd_exe.h"

namespace {

namespace fs = std::filesystem;

std::string exe() { return hapticd::test::hapticd_exe(); }

using hapticd::test::slurp;

int run(const std::string& args, const fs::path& out) {
  return std::system((exe() + " " + args + " > " + (out / "stdout.txt").string() + " 2>&1").c_str());
}

TEST(SimGloveRun, OfflineRunsAreRepeatableAndFollowTheTicks) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("hapticd_simglove_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string base = "run scenes/tests/minimal.yaml --offline --duration 0.5 --glove sim ";
  for (const char* name : {"a", "b"}) {
    ASSERT_EQ(run(base + "--seed 3 --record " + (dir / name).string(), dir), 0) << slurp(dir / "stdout.txt");
  }
  ASSERT_EQ(run(base + "--seed 4 --record " + (dir / "c").string(), dir), 0);
  const std::string a = slurp(dir / "a" / "glove.raw"), b = slurp(dir / "b" / "glove.raw"),
                    c = slurp(dir / "c" / "glove.raw");
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "same seed, same frames";
  EXPECT_FALSE(a == c) << "another seed, other noise";
  // one frame per tick at the loop's rate (scene: 1 kHz; glove: 1 kHz), stamped with the tick's time
  const hapticd::glove::GloveLog log = hapticd::glove::read_glove_log(dir / "a" / "glove.raw");
  size_t k = 0;
  for (const auto& r : log.records) {
    if (r.kind != hapticd::glove::GloveLogKind::kFrame) continue;
    EXPECT_EQ(r.tick, k);
    EXPECT_EQ(r.frame.glove_time_us, k * 1000u);
    EXPECT_EQ(r.frame.sequence, k);
    EXPECT_EQ(r.frame.sensor_count, 12);
    ++k;
  }
  EXPECT_EQ(k, 500u);
  fs::remove_all(dir);
}

}  // namespace

// `hapticd compare`: the scripted press-and-slide run against itself (same), against a perturbed
// copy (differs: names the column, tick and time; exit 1), within tolerance (same), bad input (2).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "engine/record/log_file.h"
#include "tests/support/hapticd_exe.h"

namespace fs = std::filesystem;
namespace record = hapticd::record;

namespace {

std::string run(const std::string& cmd, int& code) {
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return out;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  code = WEXITSTATUS(pclose(p));
  return out;
}

class CompareCli : public ::testing::Test {
 protected:
  void SetUp() override {
    exe_ = hapticd::test::hapticd_exe();  // cwd is the source dir (ctest)
    dir_ = fs::path(::testing::TempDir()) /
           ("hapticd_compare_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    int code = -1;
    for (const char* r : {"a", "b"}) {
      const std::string out =
          run(exe_ + " run scenes/press_slide.yaml --glove none --record " + (dir_ / r).string(), code);
      ASSERT_EQ(code, 0) << out;
    }
  }
  std::string exe_;
  fs::path dir_;
};

TEST_F(CompareCli, SameRunsAreTheSameAndAPerturbedOneDiffersWhereItWasChanged) {
  int code = -1;
  std::string out = run(exe_ + " compare " + (dir_ / "a").string() + " " + (dir_ / "b").string(), code);
  EXPECT_EQ(code, 0) << out;
  EXPECT_NE(out.find("SAME"), std::string::npos) << out;

  // golden = run b with index f_W_z raised by 0.01 N from tick 1000 on
  record::Log log = record::read_log(dir_ / "b" / "ticks.bin");
  const int col = log.column_index("f_W_index_z_N");
  ASSERT_GE(col, 0);
  const size_t w = log.header.columns.size();
  for (uint64_t r = 1000; r < log.rows; ++r) log.values[r * w + static_cast<size_t>(col)] += 0.01;
  fs::create_directories(dir_ / "golden");
  {
    record::LogWriter writer(dir_ / "golden" / "ticks.bin", dir_ / "golden" / "ticks.csv", log.header);
    for (uint64_t r = 0; r < log.rows; ++r) writer.write_row(&log.values[r * w]);
    writer.close();
  }
  out = run(exe_ + " compare " + (dir_ / "a").string() + " " + (dir_ / "golden").string(), code);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("column f_W_index_z_N: differs from tick 1000 (t = 1.000000 s)"), std::string::npos) << out;
  EXPECT_NE(out.find("DIFFER"), std::string::npos) << out;
  // within a looser force tolerance they agree
  out = run(exe_ + " compare " + (dir_ / "a").string() + " " + (dir_ / "golden").string() + " --tol-force 0.02", code);
  EXPECT_EQ(code, 0) << out;
  // bad input
  out = run(exe_ + " compare " + (dir_ / "a").string() + " " + (dir_ / "nope").string(), code);
  EXPECT_EQ(code, 2) << out;
}

TEST_F(CompareCli, ScriptedPressAndSlideRecordsStickSlipAndSaturation) {
  const record::Log log = record::read_log(dir_ / "a" / "ticks.bin");
  const auto t = log.column("t_s");
  const auto fn = log.column("f_n_index_N"), ft = log.column("f_t_index_N"), fm = log.column("f_mag_index_N");
  const auto slip = log.column("slip_index"), sat = log.column("saturated_index");
  ASSERT_FALSE(fn.empty());
  auto at = [&](double ts) { return static_cast<size_t>(std::llround(ts * 1000.0)); };
  EXPECT_NEAR(fn[at(0.5)], 1.0, 0.01);  // 2 mm at 500 N/m, within 1 %
  EXPECT_NEAR(ft[at(0.5)], 0.0, 1e-9);
  double peak_stick = 0.0;
  bool slipped = false;
  for (size_t i = at(0.6); i < at(1.6); ++i) {
    if (slip[i] == 0.0) peak_stick = std::max(peak_stick, ft[i] / fn[i]);
    slipped = slipped || slip[i] == 1.0;
  }
  EXPECT_TRUE(slipped);
  EXPECT_LE(peak_stick, 0.6 + 1e-9);
  EXPECT_GT(peak_stick, 0.58);                         // sticks up to μ_s
  EXPECT_NEAR(ft[at(1.2)] / fn[at(1.2)], 0.4, 0.004);  // slides at μ_d
  for (double f : fm) EXPECT_LE(f, 1.5);
  EXPECT_EQ(sat[at(2.0)], 1.0);
  EXPECT_NEAR(fm[at(2.0)], 1.5, 0.01);
  EXPECT_EQ(fm[at(3.45)], 0.0);  // lifted off
  EXPECT_EQ(t.size(), 3600u);
}

}  // namespace

// hapticd batch (issue 16 point 4): scenes × seeds as offline runs in parallel child processes. Every run
// is what `hapticd run --offline --seed S --record` writes (byte-identical ticks.bin), the table and
// batch.csv have a row per run, a refused scene makes its row say why and the batch exit 2 while the other
// runs complete, and a bad argument is refused before anything starts.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/files.h"
#include "tests/support/hapticd_exe.h"

namespace {

namespace fs = std::filesystem;
using hapticd::test::slurp;

using CmdResult = hapticd::test::HapticdResult;
using hapticd::test::run_hapticd;

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(BatchCli, RunsEverySeedInParallelAsHapticdRunWouldAndTabulatesThem) {
  const fs::path out = hapticd::test::fresh_temp_dir("batch_ok") / "b";
  const CmdResult r =
      run_hapticd("batch scenes/demo.yaml --seeds 3 --seed 5 --jobs 2 --duration 0.3 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (int s = 5; s < 8; ++s) {
    const std::string name = "demo-seed" + std::to_string(s);
    EXPECT_NE(r.output.find(name), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(out / name / "ticks.bin")) << name;
    const std::string manifest = slurp(out / name / "manifest.json");
    EXPECT_NE(manifest.find("\"completed\""), std::string::npos) << name;
    // two runs at a time fill the CPUs: a two-hand run would not spin a worker thread beside them
    EXPECT_NE(manifest.find("\"--serial-hands\""), std::string::npos) << name;
  }
  EXPECT_NE(r.output.find("3 runs, 2 at a time"), std::string::npos) << r.output;
  EXPECT_EQ(lines(slurp(out / "batch.csv")), 4);  // header and one row per run
  // the same run by hand: the same ticks, byte for byte
  const fs::path alone = hapticd::test::fresh_temp_dir("batch_alone") / "r";
  const CmdResult a = run_hapticd("run scenes/demo.yaml --offline --seed 6 --duration 0.3 --record " + alone.string());
  ASSERT_EQ(a.exit_code, 0) << a.output;
  EXPECT_TRUE(slurp(out / "demo-seed6" / "ticks.bin") == slurp(alone / "ticks.bin")) << "not byte-identical";
  EXPECT_FALSE(slurp(out / "demo-seed5" / "ticks.bin") == slurp(out / "demo-seed6" / "ticks.bin"))
      << "two seeds gave the same run";
}

TEST(BatchCli, ARefusedRunSaysWhyAndTheOthersComplete) {
  const fs::path dir = hapticd::test::fresh_temp_dir("batch_bad");
  {
    std::ofstream bad(dir / "broken.yaml");
    bad << "format: hapticd-scene/1\nloop: {rate_hz: -5}\n";
  }
  const fs::path out = dir / "b";
  const CmdResult r = run_hapticd("batch scenes/demo.yaml " + (dir / "broken.yaml").string() +
                                  " --jobs 2 --duration 0.2 --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("broken-seed1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rate_hz"), std::string::npos) << "the run's own reason is in the table:\n" << r.output;
  EXPECT_TRUE(fs::exists(out / "demo-seed1" / "ticks.bin"));
  EXPECT_TRUE(fs::exists(out / "broken-seed1.log"));
}

TEST(BatchCli, BadArgumentsAreRefusedBeforeAnythingStarts) {
  const fs::path out = hapticd::test::fresh_temp_dir("batch_args") / "b";
  CmdResult r = run_hapticd("batch no/such/scene.yaml --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no/such/scene.yaml"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  r = run_hapticd("batch scenes/demo.yaml --jobs 0 --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = run_hapticd("batch scenes/demo.yaml scenes/demo.yaml --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("share a file name"), std::string::npos) << r.output;
}

}  // namespace

// ISSUE15 rows 6, 16, 17, 18 through the hapticd binary: values that overflow are refused at load; every
// "lost" signal holds the devices neutral with no force; devices_neutral records what the servos did.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "drivers/glove/replay/glove_log.h"
#include "engine/record/log_file.h"
#include "tests/support/files.h"
#include "tests/support/hapticd_exe.h"

namespace {

namespace fs = std::filesystem;
using hapticd::test::slurp;

struct Result {
  int code = -1;
  std::string out, err;
};

Result run(const std::vector<std::string>& args, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  std::string cmd = hapticd::test::hapticd_exe();
  for (const std::string& a : args) cmd += " '" + a + "'";
  cmd += " > '" + out.string() + "' 2> '" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// Row 6: a radius that overflows what the engine derives from it is refused at load, naming key and line.
TEST(FaultsCli, OverflowingGeometryIsRefusedAtLoad) {
  const fs::path dir = hapticd::test::fresh_temp_dir("faults_radius");
  const std::string scene = (dir / "big.yaml").string();
  std::ofstream(scene) << "format: hapticd-scene/1\n"
                          "name: big\n"
                          "entities:\n"
                          "  - name: ball\n"
                          "    collider: {type: sphere, radius: 1e308}\n"
                          "  - name: far\n"
                          "    transform: {position: [0, 0, 2e3]}\n"
                          "    collider: {type: box, half_extents: [0.1, 0.1, 1e4]}\n"
                          "glove: {driver: none}\n"
                          "script:\n"
                          "  index: {motion: press, start: [0.0, 0.0, 0.80], depth_m: 0.01, period_s: 1.0}\n";
  for (const char* cmd : {"check", "run"}) {
    const Result r = run({cmd, scene}, dir);
    EXPECT_EQ(r.code, 2) << cmd << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find("big.yaml:5"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("key 'radius'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("in (0, 1000] (m)"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("big.yaml:7"), std::string::npos) << "position beyond 1000 m\n" << r.err;
    EXPECT_NE(r.err.find("big.yaml:8"), std::string::npos) << "half extent beyond 1000 m\n" << r.err;
  }
}

struct Ticks {
  std::vector<double> neutral, faults;
  std::vector<bool> force;  // some finger has a force
};

Ticks read_ticks(const fs::path& rec) {
  const auto log = hapticd::record::read_log(rec / "ticks.bin");
  Ticks t;
  t.neutral = log.column("devices_neutral");
  t.faults = log.column("faults");
  t.force.assign(log.rows, false);
  for (const char* f : {"f_mag_thumb_N", "f_mag_index_N", "f_mag_middle_N"}) {
    const auto c = log.column(f);
    for (size_t i = 0; i < c.size(); ++i)
      if (c[i] > 0.0) t.force[i] = true;
  }
  return t;
}

// Rows 16, 17, 18 on the demo scene (sim glove, three devices): a recorded run, then replays of its
// glove.raw with (a) every frame of ticks [200, 600) flagged lost, (b) no frame before tick 100.
TEST(FaultsCli, EveryLostSignalIsNeutralWithNoForceAndRecordedAsSuch) {
  const fs::path dir = hapticd::test::fresh_temp_dir("faults_lost");
  const Result a =
      run({"run", "scenes/demo.yaml", "--offline", "--duration", "1", "--record", (dir / "A").string()}, dir);
  ASSERT_EQ(a.code, 0) << a.err;
  const Ticks ta = read_ticks(dir / "A");
  ASSERT_EQ(ta.neutral.size(), 1000u);
  int force_ticks = 0;
  for (size_t i = 0; i < 1000; ++i) force_ticks += ta.force[i] ? 1 : 0;
  ASSERT_GT(force_ticks, 100) << "the demo touches objects (else this test proves nothing)";
  EXPECT_EQ(ta.neutral[500], 0.0) << "the devices act in the recorded run";

  hapticd::glove::GloveLog log = hapticd::glove::read_glove_log(dir / "A" / "glove.raw");
  auto write = [&](const fs::path& p, auto keep_and_edit) {
    hapticd::glove::GloveLogWriter w(p, log.header);
    for (hapticd::glove::GloveLogRecord r : log.records)
      if (keep_and_edit(r)) w.write(r);
    w.close();
  };
  using hapticd::glove::GloveLogKind;
  write(dir / "flagged.raw", [](hapticd::glove::GloveLogRecord& r) {
    if (r.kind == GloveLogKind::kFrame && r.tick >= 200 && r.tick < 600) r.tracking_lost = true;
    return true;
  });
  write(dir / "late.raw",
        [](hapticd::glove::GloveLogRecord& r) { return r.kind != GloveLogKind::kFrame || r.tick >= 100; });

  // (a) row 17: flagged frames honoured; row 16: devices_neutral 1 while tracking is lost
  const Result b = run({"run", "scenes/demo.yaml", "--offline", "--duration", "1", "--glove",
                        "replay:" + (dir / "flagged.raw").string(), "--record", (dir / "B").string()},
                       dir);
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_NE(b.out.find("tracking      lost for 400 ticks"), std::string::npos) << b.out;
  const Ticks tb = read_ticks(dir / "B");
  ASSERT_EQ(tb.neutral.size(), 1000u);
  for (size_t i = 200; i < 600; ++i) {
    ASSERT_EQ(tb.neutral[i], 1.0) << "tick " << i;
    ASSERT_FALSE(tb.force[i]) << "tick " << i;
    ASSERT_EQ(static_cast<int>(tb.faults[i]) & 1, 1) << "tracking-lost bit, tick " << i;
  }
  EXPECT_EQ(tb.neutral[199], 0.0);
  EXPECT_EQ(tb.neutral[700], 0.0) << "commands resume when tracking returns";

  // (b) row 18: no frame yet is lost, for every driver: neutral and no force from tick 0
  const Result c = run({"run", "scenes/demo.yaml", "--offline", "--duration", "1", "--glove",
                        "replay:" + (dir / "late.raw").string(), "--record", (dir / "C").string()},
                       dir);
  ASSERT_EQ(c.code, 0) << c.err;
  const Ticks tc = read_ticks(dir / "C");
  ASSERT_EQ(tc.neutral.size(), 1000u);
  for (size_t i = 0; i < 100; ++i) {
    ASSERT_EQ(tc.neutral[i], 1.0) << "tick " << i;
    ASSERT_FALSE(tc.force[i]) << "tick " << i;
  }
  EXPECT_NE(c.out.find("tracking      lost for 100 ticks"), std::string::npos) << c.out;
  EXPECT_EQ(tc.neutral[500], 0.0);
}

}  // namespace

// End to end with the hapticd binary: a real-time run with the serial glove (the fake pty glove
// streaming) recorded with --record; an offline replay of its glove.raw reproduces ticks.bin bit for
// bit; `hapticd export --glove-csv` writes one row per sensor per frame.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "drivers/glove/replay/glove_log.h"
#include "tests/drivers/glove/glove_test_util.h"
#include "tests/drivers/glove/pty_glove.h"
#include "tests/support/hapticd_exe.h"

namespace hapticd::glove {
namespace {

namespace fs = std::filesystem;

std::string env(const char* k) {
  const char* v = std::getenv(k);
  return v ? v : "";
}

int run(const std::string& cmd) {
  const int st = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string slurp(const fs::path& p) {
  std::string s(fs::exists(p) ? static_cast<size_t>(fs::file_size(p)) : 0u, '\0');
  std::ifstream in(p, std::ios::binary);
  in.read(s.data(), static_cast<std::streamsize>(s.size()));
  return s;
}

TEST(GloveReplayRunTest, OfflineReplayOfARecordedSerialRunIsBitForBit) {
  const std::string exe = hapticd::test::hapticd_exe();
  const std::string src = HAPTICD_SOURCE_PATH;
  if (exe.empty() || !fs::exists(exe)) GTEST_SKIP() << "HAPTICD_EXE not built";
  const fs::path dir =
      fs::path(env("TMPDIR").empty() ? "/tmp" : env("TMPDIR")) / ("hapticd-replay-run-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scene = src + "/scenes/tests/minimal.yaml";

  // the pty glove streams 12-sensor frames at ~200 Hz until the recorded run ends
  test::PtyGlove fake((dir / "ttyGLOVE").string());
  fake.set_pace_baud(1000000);
  std::atomic<bool> streaming{true};
  std::thread feeder([&] {
    std::mt19937 rng(5);
    for (uint32_t i = 0; streaming.load(); ++i) {
      fake.send_frame(test::random_frame(rng, 12, i, 5000ull * i));
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  const int rc = run(exe + " run " + scene + " --realtime --duration 1 --glove serial:" + (dir / "ttyGLOVE").string() +
                     "@1000000 --record " + (dir / "A").string());
  streaming.store(false);
  feeder.join();
  ASSERT_EQ(rc, 0);
  ASSERT_TRUE(fs::exists(dir / "A" / "glove.raw"));
  const GloveLog log = read_glove_log(dir / "A" / "glove.raw");
  size_t frames = 0, sensor_rows = 0;
  for (const auto& r : log.records) {
    if (r.kind != GloveLogKind::kFrame) continue;
    ++frames;
    sensor_rows += r.frame.sensor_count;
  }
  EXPECT_GT(frames, 50u);  // ~200 Hz for about a second
  EXPECT_EQ(log.header.loop_rate_hz, 1000.0);

  // offline replays, twice: each reproduces the recorded run's ticks.bin exactly — unless the loaded
  // test machine made the real-time run trip its watchdog (devices latched neutral: a wall-clock event
  // no replay can see); then every column but those that show the latch must still agree
  const std::string a_csv = slurp(dir / "A" / "ticks.csv");
  // rows split into fields, without the columns a latch changes; tripped = some row has neutral_latched set
  auto strip_neutral = [](const std::string& csv, bool* tripped) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(csv);
    std::string line;
    std::vector<size_t> drop;  // descending
    size_t latched = SIZE_MAX;
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::istringstream ls(line);
      for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
      if (rows.empty()) {
        for (size_t i = f.size(); i-- > 0;)
          if (f[i] == "devices_neutral" || f[i] == "neutral_latched" || f[i] == "faults") drop.push_back(i);
        for (size_t i = 0; i < f.size(); ++i)
          if (f[i] == "neutral_latched") latched = i;
      } else if (latched < f.size() && f[latched] != "0" && tripped) {
        *tripped = true;
      }
      for (size_t i : drop)
        if (i < f.size()) f.erase(f.begin() + static_cast<std::ptrdiff_t>(i));
      rows.push_back(f);
    }
    return rows;
  };
  bool watchdog_tripped = false;
  const auto a_rows = strip_neutral(a_csv, &watchdog_tripped);
  for (const char* out : {"B", "C"}) {
    ASSERT_EQ(run(exe + " run " + scene + " --offline --duration 1 --glove replay:" +
                  (dir / "A" / "glove.raw").string() + " --record " + (dir / out).string()),
              0);
    if (!watchdog_tripped) {
      EXPECT_EQ(slurp(dir / "A" / "ticks.bin"), slurp(dir / out / "ticks.bin")) << out;
      EXPECT_EQ(a_csv, slurp(dir / out / "ticks.csv")) << out;
    } else {
      EXPECT_EQ(a_rows, strip_neutral(slurp(dir / out / "ticks.csv"), nullptr)) << out;
    }
  }
  EXPECT_EQ(slurp(dir / "B" / "ticks.bin"), slurp(dir / "C" / "ticks.bin"));

  ASSERT_EQ(run(exe + " export " + (dir / "A").string() + " --glove-csv " + (dir / "glove.csv").string()), 0);
  std::ifstream csv(dir / "glove.csv");
  std::string line;
  size_t rows = 0;
  std::getline(csv, line);
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, sensor_rows);

  // bad input: exit 2
  EXPECT_EQ(run(exe + " run " + scene + " --offline --duration 1 --glove replay:" + (dir / "nothing.raw").string()), 2);
  EXPECT_EQ(run(exe + " export " + (dir / "nothing").string() + " --glove-csv " + (dir / "x.csv").string()), 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hapticd::glove

namespace hapticd::glove {
namespace {

// ISSUE15 row 18: a serial glove before its first frame (inside the driver's tracking timeout, so its
// health says "not lost") is lost for the loop: the devices are neutral from tick 0 until frames come.
TEST(GloveSerialRunTest, BeforeItsFirstFrameTheGloveIsLostAndTheDevicesNeutral) {
  const std::string exe = hapticd::test::hapticd_exe();
  const std::string src = HAPTICD_SOURCE_PATH;
  if (exe.empty() || !fs::exists(exe)) GTEST_SKIP() << "HAPTICD_EXE not built";
  const fs::path dir =
      fs::path(env("TMPDIR").empty() ? "/tmp" : env("TMPDIR")) / ("hapticd-serial-first-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  test::PtyGlove fake((dir / "ttyGLOVE").string());
  fake.set_pace_baud(1000000);
  std::atomic<bool> streaming{true};
  std::thread feeder([&] {
    std::mt19937 rng(9);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the run starts with no frame
    for (uint32_t i = 0; streaming.load(); ++i) {
      fake.send_frame(test::random_frame(rng, 12, i, 5000ull * i));
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  const int rc = run(exe + " run " + src + "/scenes/demo.yaml --realtime --duration 2.5 --glove serial:" +
                     (dir / "ttyGLOVE").string() + "@1000000 --device sim --record " + (dir / "A").string());
  streaming.store(false);
  feeder.join();
  ASSERT_EQ(rc, 0);
  std::istringstream in(slurp(dir / "A" / "ticks.csv"));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::istringstream ls(line); std::getline(ls, line, ',');) names.push_back(line);
  auto col = [&](const std::string& n) {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return i;
    return names.size();
  };
  const size_t c_frames = col("glove_frames"), c_neutral = col("devices_neutral"), c_faults = col("faults"),
               c_latched = col("neutral_latched");
  ASSERT_LT(std::max({c_frames, c_neutral, c_faults}), names.size());
  size_t tick = 0, before_first = 0;
  bool first_seen = false, acted_after = false, latched = false;
  for (; std::getline(in, line); ++tick) {
    std::vector<std::string> f;
    for (std::istringstream ls(line); std::getline(ls, line, ',');) f.push_back(line);
    ASSERT_GT(f.size(), std::max({c_frames, c_neutral, c_faults}));
    if (std::stod(f[c_frames]) > 0) first_seen = true;
    if (c_latched < f.size() && f[c_latched] != "0") latched = true;  // a watchdog trip on a loaded machine
    if (!first_seen) {
      ++before_first;
      EXPECT_EQ(f[c_neutral], "1") << "tick " << tick;
      EXPECT_EQ(std::stoi(f[c_faults]) & 1, 1) << "tracking-lost bit, tick " << tick;
    } else if (f[c_neutral] == "0") {
      acted_after = true;
    }
  }
  EXPECT_GT(before_first, 100u) << "the run started before the first frame (else this test proves nothing)";
  if (!latched) {
    EXPECT_TRUE(acted_after) << "the devices act once frames flow";
  }
  fs::remove_all(dir);
}

// The scene's range keys reach the glove: a glove that applies them runs (and its glove.raw records
// them), one that refuses them stops the run at start (exit 1) with both sets of ranges named.
TEST(GloveSerialRunTest, TheScenesRangesAreSetOrTheRunIsRefused) {
  const std::string exe = hapticd::test::hapticd_exe();
  const std::string src = HAPTICD_SOURCE_PATH;
  if (exe.empty() || !fs::exists(exe)) GTEST_SKIP() << "HAPTICD_EXE not built";
  const fs::path dir = fs::path(env("TMPDIR").empty() ? "/tmp" : env("TMPDIR")) /
                       ("hapticd-serial-ranges-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::create_directory_symlink(fs::path(src) / "scenes" / "meshes", dir / "meshes");
  // the demo scene with the serial glove and range keys in place of the simulated glove
  std::string scene = slurp(fs::path(src) / "scenes" / "demo.yaml");
  const std::string sim = "  driver: sim\n";
  const size_t at = scene.find(sim, scene.find("glove:"));
  ASSERT_NE(at, std::string::npos);
  const size_t end = scene.find('\n', scene.find("options:", at));
  scene.replace(at, end + 1 - at,
                "  driver: serial:" + (dir / "ttyGLOVE").string() +
                    "@1000000\n  options: {acc_range_g: 8, gyro_range_dps: 1000}\n");
  std::ofstream(dir / "scene.yaml") << scene;
  test::PtyGlove fake((dir / "ttyGLOVE").string());
  const std::string cmd = exe + " run " + (dir / "scene.yaml").string() + " --realtime --duration 0.2 --device sim ";
  int status = 0;
  const std::string ok = hapticd::test::run_command(cmd + "--record " + (dir / "A").string() + " 2>&1", status);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << ok;
  EXPECT_EQ(fake.gyro_range(), 2);  // ±1000 °/s set on the glove
  const GloveLog log = read_glove_log(dir / "A" / "glove.raw");
  ASSERT_TRUE(log.ranges);
  EXPECT_EQ(log.ranges->acc, AccRange::k8g);
  EXPECT_EQ(log.ranges->gyro, GyroRange::k1000dps);

  fake.set_ranges(1, 3, 1);
  fake.on_set_ranges(test::PtyGlove::OnSetRanges::kRefuse);
  const std::string refused = hapticd::test::run_command(cmd + "2>&1", status);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << refused;
  EXPECT_NE(
      refused.find("refused SET_RANGES ±8 g, ±1000 °/s, ±1.3 Ga (bad argument); it reports ±4 g, ±2000 °/s, ±1.3 Ga"),
      std::string::npos)
      << refused;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hapticd::glove

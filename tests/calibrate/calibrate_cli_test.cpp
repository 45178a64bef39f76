// `hapticd calibrate` as a user runs it: the simulated glove's scripted session writes a calibration
// file that `run` loads; the scene's own filter parameters run the session; a scene without a live
// glove is refused with exit 2.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "drivers/glove/sim/experiments/tracking.h"
#include "engine/hand/hand_model.h"
#include "tests/support/files.h"
#include "tests/support/hapticd_exe.h"

namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) { return hapticd::test::fresh_temp_dir("calibrate_" + name); }

using hapticd::test::slurp;

// runs hapticd with `args` (a shell word list), stdout and stderr together; returns the exit code
int hapticd(const std::string& args, std::string& output) {
  const std::string cmd = hapticd::test::hapticd_exe() + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return -1;
  char buf[4096];
  output.clear();
  while (size_t n = std::fread(buf, 1, sizeof buf, p)) output.append(buf, n);
  const int status = ::pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A small scene: the demo's hand and glove (sim), the given filter section, no objects.
fs::path write_scene(const fs::path& dir, const std::string& name, const std::string& filter,
                     const std::string& extra = "") {
  const fs::path p = dir / (name + ".yaml");
  std::ofstream(p) << "format: hapticd-scene/1\nname: " << name << "\n"
                   << "hand: {side: right, sensor_layout: paper-12" << extra << "}\n"
                   << "glove: {driver: sim, options: {seed: 5}}\n"
                   << "filter: " << filter << "\n"
                   << "loop: {rate_hz: 1000, clock: offline, duration_s: 0.5}\n";
  return p;
}

TEST(CalibrateCli, SimulatedSessionWritesAFileThatRunLoads) {
  const fs::path dir = temp_dir("sim");
  const fs::path scene = write_scene(dir, "cal", "{name: gn-cf}");
  std::string out;
  ASSERT_EQ(hapticd("calibrate " + scene.string() + " --out " + (dir / "cal.json").string(), out), 0) << out;
  EXPECT_NE(out.find("link lengths fitted"), std::string::npos) << out;
  const nlohmann::json cal = nlohmann::json::parse(slurp(dir / "cal.json"));
  ASSERT_TRUE(cal.contains("link_length_fit")) << cal.dump();
  EXPECT_GT(cal["link_length_fit"]["condition_number"].get<double>(), 1.0) << cal.dump();
  EXPECT_EQ(cal["layout"], "paper-12");
  // the scene pointed at the file runs with it
  const fs::path calibrated =
      write_scene(dir, "calibrated", "{name: gn-cf}", ", calibration: " + (dir / "cal.json").string());
  ASSERT_EQ(hapticd("run " + calibrated.string(), out), 0) << out;
  EXPECT_NE(out.find("ticks         500"), std::string::npos) << out;
}

TEST(CalibrateCli, TheScenesFilterParametersRunTheSession) {
  const fs::path dir = temp_dir("params");
  std::string out;
  const fs::path a = write_scene(dir, "a", "{name: gn-cf}");
  const fs::path b = write_scene(dir, "b", "{name: gn-cf, params: {iterations: 1}}");
  ASSERT_EQ(hapticd("calibrate " + a.string() + " --out " + (dir / "a.json").string(), out), 0) << out;
  ASSERT_EQ(hapticd("calibrate " + b.string() + " --out " + (dir / "b.json").string(), out), 0) << out;
  ASSERT_EQ(hapticd("calibrate " + a.string() + " --out " + (dir / "a2.json").string(), out), 0) << out;
  EXPECT_EQ(slurp(dir / "a.json"), slurp(dir / "a2.json")) << "the scripted session is deterministic";
  EXPECT_NE(slurp(dir / "a.json"), slurp(dir / "b.json")) << "one Gauss-Newton iteration fuses differently";
}

// `--hand left` calibrates the left hand of a two-hand scene (its own glove and hand model).
TEST(CalibrateCli, HandPicksOneHandOfATwoHandScene) {
  const fs::path dir = temp_dir("two_hands");
  std::string out;
  ASSERT_EQ(hapticd("calibrate scenes/two_hands.yaml --hand left --out " + (dir / "left.json").string(), out), 0)
      << out;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "left.json"))["side"], "left");
}

TEST(CalibrateCli, RefusesASceneWithoutALiveGlove) {
  const fs::path dir = temp_dir("none");
  const fs::path p = dir / "scripted.yaml";  // scripted fingertips, no glove
  std::ofstream(p) << "format: hapticd-scene/1\nglove: {driver: none}\n"
                   << "script: {index: {waypoints: [{t_s: 0, position: [0, 0, 0.1]}]}}\n";
  std::string out;
  EXPECT_EQ(hapticd("calibrate " + p.string() + " --out " + (dir / "x.json").string(), out), 2) << out;
  EXPECT_NE(out.find("calibrate needs a glove"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "x.json"));
}

// The routine from a recording: a glove.raw of the routine's poses at the firmware's default 100 frames/s
// (the fixed-count still window was refused there) calibrates the hand and the sensors offline; the
// scene pointed at the result runs with the sensors' file, listed in resolved.json.
TEST(CalibrateCli, RunsTheRoutineFromARecordingAndRunLoadsTheSensors) {
  const fs::path dir = temp_dir("replay");
  fs::create_directories(dir / "rec");
  hapticd::experiments::write_routine_recording((dir / "rec" / "glove.raw").string(),
                                                hapticd::hand::make_hand_model({}), 7, 100.0);
  const fs::path scene = write_scene(dir, "cal", "{name: gn-cf}");
  std::string out;
  ASSERT_EQ(hapticd("calibrate " + scene.string() + " --glove replay:" + (dir / "rec").string() + " --out " +
                        (dir / "cal.json").string(),
                    out),
            0)
      << out;
  EXPECT_NE(out.find("zero pose (mounts) done"), std::string::npos) << out;
  // the pinches are found and answered; whether the lengths are fitted depends on the seed's errors (seeds
  // 2, 3 fit; 1, 7 keep them at 3.2-4.1 mm rms over the 3 mm bar, at 100 and at 1000 frames/s alike), and
  // the fit itself is tested by tests/calibrate/routine_test
  EXPECT_NE(out.find("pinches (link lengths)"), std::string::npos) << out;
  EXPECT_NE(out.find("link lengths "), std::string::npos) << out;
  const nlohmann::json sensors = nlohmann::json::parse(slurp(dir / "cal.sensors.json"));
  ASSERT_EQ(sensors["sensors"].size(), 12u) << sensors.dump();
  for (const auto& s : sensors["sensors"]) {
    EXPECT_TRUE(s["mag_in_place"].get<bool>()) << s.dump();
    EXPECT_LT(s["mag_fit_error"].get<double>(), 0.02) << s.dump();
  }
  const fs::path calibrated =
      write_scene(dir, "calibrated", "{name: gn-cf}", ", calibration: " + (dir / "cal.json").string());
  ASSERT_EQ(hapticd("run " + calibrated.string() + " --record " + (dir / "run").string(), out), 0) << out;
  const nlohmann::json resolved = nlohmann::json::parse(slurp(dir / "run" / "resolved.json"));
  ASSERT_EQ(resolved["sensor_calibration"].size(), 12u) << resolved.dump();
  EXPECT_EQ(resolved["sensor_calibration"][0]["mag_field_uT"], sensors["sensors"][0]["mag_field_uT"]);
  EXPECT_EQ(resolved["glove"]["imu_delay_s"].get<double>(), 0.0048);  // the scene's default, as the run used it
}

}  // namespace

// The device stage wired into the loop: scene devices → Model, forces → servo commands through the
// runner, neutral in the very tick tracking is lost, columns, and scene errors naming file:line:col.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "engine/loop/runner.h"
#include "engine/scene/scene.h"
#include "tests/support/fake_drivers.h"

namespace hapticd::loop {
namespace {

const char* kScene = R"(format: hapticd-scene/1
name: devices
glove: {driver: sim}
devices:
  - {finger: index, driver: sim, max_force_n: 1.2}
  - finger: thumb
    driver: sim
    geometry: {r_static_m: 0.012, phi0_deg: 0, slew_deg_s: 0, neutral_us: 1490}
loop: {rate_hz: 1000, clock: offline, duration_s: 1, seed: 3}
)";

Model compile_text(const std::string& yaml) { return compile(scene::parse_scene(yaml, "scene.yaml", ".", {false})); }

std::string compile_error(const std::string& yaml) {
  try {
    (void)compile_text(yaml);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Scripted force and tracking for the tests below (a "device_forces" stage stand-in).
test::FakeGloveDriver* g_glove = nullptr;
void press_stage(const Model&, Data& d) {
  d.device.f_F_N[0] = Vec3(0.0, 0.0, -1.0);
  d.device.f_F_N[1] = Vec3(0.3, 0.0, -0.8);
  if (g_glove != nullptr) g_glove->tracking_lost = d.tick >= 500 && d.tick < 600;
}

TEST(DeviceStage, SceneDevicesCompile) {
  const Model m = compile_text(kScene);
  ASSERT_EQ(m.device.count, 2);
  EXPECT_EQ(m.device.params[0].finger, Finger::kIndex);
  EXPECT_EQ(m.device.params[0].render.f_max_N, 1.2);
  EXPECT_EQ(m.device.params[1].geometry.r_static_m, 0.012);
  EXPECT_EQ(m.device.params[1].geometry.phi0_rad, 0.0);
  for (const auto& c : m.device.params[1].calibration) EXPECT_EQ(c.neutral_us, 1490.0);
  EXPECT_EQ(m.device.ticks_per_frame, 20);
  bool pulse = false, pose = false;
  for (const Column& c : m.columns) {
    pulse = pulse || c.name == "device_thumb_pulse2_us";
    pose = pose || c.name == "device_index_alpha_rad";
  }
  EXPECT_TRUE(pulse && pose);
}

TEST(DeviceStage, RunsThroughTheRunnerWithNeutralOnTrackingLoss) {
  const Model m = compile_text(kScene);
  Data d = make_data(m);
  Pipeline p = default_pipeline();
  ASSERT_NE(find_stage(p, "device_forces"), nullptr);
  find_stage(p, "device_forces")->fn = &press_stage;
  test::FakeGloveDriver glove;
  g_glove = &glove;
  test::FakeDeviceDriver dev;
  Drivers drv{&glove, {&dev}};
  Runner runner(m);
  // 500 ticks of pressing, then tracking is lost at tick 500 (the glove reports it at read time of 501)
  RunOptions o;
  o.ticks = 501;
  runner.run(d, p, drv, {}, o);
  EXPECT_FALSE(d.servo.neutral);
  EXPECT_GT(d.servo.pulse_us[0][0], 1600);  // 1 N pressed: wires wound in
  const double column = m.columns[0].get(d, m.columns[0].arg);
  (void)column;
  o.ticks = 1;
  runner.run(d, p, drv, {}, o);  // the tick in which the runner sees tracking lost
  EXPECT_TRUE(d.tracking_lost);
  EXPECT_TRUE(d.servo.neutral);  // the command itself is neutral in that same tick
  EXPECT_TRUE(d.device.neutral_reason & device::kFaultTrackingLost);
  EXPECT_EQ(d.servo.pulse_us[1][0], 1490);
  g_glove = nullptr;
}

TEST(DeviceStage, BadGeometryNamesTheKey) {
  std::string bad = kScene;
  bad.replace(bad.find("r_static_m: 0.012"), 17, "r_static_m: -0.01");
  const std::string e = compile_error(bad);
  EXPECT_NE(e.find("scene.yaml:8:"), std::string::npos) << e;
  EXPECT_NE(e.find("r_static"), std::string::npos) << e;
  std::string typo = kScene;
  typo.replace(typo.find("phi0_deg"), 8, "phi_deg");
  const std::string t = compile_error(typo);
  EXPECT_NE(t.find("unknown key"), std::string::npos) << t;
  EXPECT_NE(t.find("phi0_deg"), std::string::npos) << t;  // did you mean
  std::string both = kScene;
  both.replace(both.find("phi0_deg: 0"), 11, "spool_radius_m: 0.004, horn_radius_m: 0.01");
  EXPECT_NE(compile_error(both).find("spool or by a horn"), std::string::npos);
}

TEST(DeviceStage, CalibrationFileFromTheScene) {
  const std::string dir = std::filesystem::temp_directory_path() / "hapticd_device_stage_test";
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir + "/cal.json")
        << R"({"servos": [{"neutral_us": 1520}, {"neutral_us": 1480, "direction": -1}, {}]})";
  }
  std::string yaml = kScene;
  yaml.replace(yaml.find("max_force_n: 1.2}"), 17, "max_force_n: 1.2, calibration: cal.json}");
  const Model m = compile(scene::parse_scene(yaml, dir + "/scene.yaml", dir));
  EXPECT_EQ(m.device.params[0].calibration[0].neutral_us, 1520.0);
  EXPECT_EQ(m.device.params[0].calibration[1].direction, -1);
  std::ofstream(dir + "/cal.json") << R"({"servos": [{"neutral_us": 1520}]})";
  try {
    (void)compile(scene::parse_scene(yaml, dir + "/scene.yaml", dir));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.yaml:5:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("servos"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hapticd::loop

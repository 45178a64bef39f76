// The simulated rig links the devices' motors to the glove explicitly: recording the glove (--record
// wraps it in a RecordingGlove) must not change a single sensor count, on a scene whose devices' motors
// move and whose glove carries their dipoles. Before the rig, the link was found by
// dynamic_cast<SimGlove*> on the (wrapped) glove and silently vanished under --record: that run equals
// the unlinked one below, which this test proves differs.
#include "drivers/rig/sim_rig.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "drivers/device/factory.h"
#include "drivers/glove/factory.h"
#include "drivers/glove/replay/recording_glove.h"
#include "engine/loop/runner.h"
#include "engine/scene/scene.h"

namespace hapticd::rig {
namespace {

// Every magnetometer count and status of every frame, and the largest motor activity seen.
struct SensorTrace final : loop::TickSink {
  std::vector<int16_t> mag;
  std::vector<uint8_t> status;
  const SimRig* rig = nullptr;
  double max_activity = 0.0;
  void on_tick(const loop::Model&, const loop::Data& d) noexcept override {
    for (int i = 0; i < d.glove_frame_count; ++i) {
      const GloveFrame& f = d.glove_frames[static_cast<size_t>(i)];
      for (int s = 0; s < f.sensor_count; ++s) {
        for (int16_t c : f.sensors[static_cast<size_t>(s)].mag) mag.push_back(c);
        status.push_back(f.sensors[static_cast<size_t>(s)].status);
      }
    }
    if (rig != nullptr && rig->devices() != nullptr)
      for (const auto& dev : rig->devices()->motors().motors)
        for (const auto& s : dev) max_activity = std::max(max_activity, s.activity);
  }
};

// The demo scene with a device magnet on every finger and a strong activity gain.
scene::SceneSpec linked_scene() {
  std::ifstream in("scenes/demo.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string opts = "options: {seed: 7, motion: random, ";
  const size_t at = text.find(opts);
  EXPECT_NE(at, std::string::npos) << "scenes/demo.yaml's glove options changed";
  text.insert(at + opts.size(), "devices: all, motor_activity_gain: 2.0, ");
  return scene::parse_scene(text, "demo+devices.yaml", "scenes");
}

enum class Wiring { kLinked, kLinkedAndRecorded, kUnlinked };

SensorTrace run(const scene::SceneSpec& spec, Wiring wiring, const std::filesystem::path& log) {
  loop::CompileOptions co;
  co.clock = loop::ClockKind::kOffline;
  co.duration_s = 1.5;
  const loop::Model m = loop::compile(spec, co);
  loop::Data d = loop::make_data(m);
  SimRig rig;
  std::unique_ptr<glove::GloveDriver> g = rig.add_glove(glove::make_sim_glove(spec, m));
  std::unique_ptr<device::DeviceDriver> dev = wiring == Wiring::kUnlinked
                                                  ? device::make_device_driver("sim", m.device, m.dt_s)
                                                  : rig.add_devices(device::make_sim_device(m.device, m.dt_s));
  if (wiring == Wiring::kLinkedAndRecorded)
    g = std::make_unique<glove::RecordingGlove>(std::move(g), log, m.loop.rate_hz, /*lossless=*/true);
  g->start();
  dev->start();
  SensorTrace trace;
  trace.rig = &rig;
  trace.mag.reserve(60000);
  trace.status.reserve(20000);
  loop::Drivers drv;
  drv.glove = g.get();
  drv.devices.push_back(dev.get());
  std::vector<loop::TickSink*> sinks{&trace};
  loop::Runner runner(m);
  runner.run(d, loop::default_pipeline(), drv, sinks, {});
  dev->stop();
  g->stop();
  return trace;
}

TEST(SimRig, RecordingTheGloveKeepsTheMotorsField) {
  const scene::SceneSpec spec = linked_scene();
  const auto log = std::filesystem::temp_directory_path() / ("sim_rig_test_" + std::to_string(::getpid()) + ".raw");
  const SensorTrace linked = run(spec, Wiring::kLinked, log);
  const SensorTrace recorded = run(spec, Wiring::kLinkedAndRecorded, log);
  const SensorTrace unlinked = run(spec, Wiring::kUnlinked, log);
  std::filesystem::remove(log);

  ASSERT_EQ(linked.mag.size(), 1500u * 12u * 3u);  // ticks × sensors × axes
  EXPECT_GT(linked.max_activity, 0.5) << "the scene's servos must move for this test to mean anything";
  EXPECT_NE(linked.mag, unlinked.mag) << "the motors' activity must reach the magnetometers";
  EXPECT_EQ(recorded.mag, linked.mag) << "--record must not cut the motors' link to the glove";
  EXPECT_EQ(recorded.status, linked.status);
}

TEST(SimRig, LinkIsANoOpWithoutBothParts) {
  SimRig rig;
  rig.link_motors();  // nothing added
  EXPECT_EQ(rig.glove(), nullptr);
  EXPECT_EQ(rig.devices(), nullptr);
}

}  // namespace
}  // namespace hapticd::rig

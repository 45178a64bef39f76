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
#include "tests/support/alloc_counter.h"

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

// A RowSink over preallocated rows (what the recorder's truth log is to the rig).
struct VectorSink final : RowSink {
  std::size_t w = 0, rows = 0;
  std::vector<double> values;
  VectorSink(std::size_t width, std::size_t capacity) : w(width), values(width * capacity) {}
  double* begin_row() noexcept override { return (rows + 1) * w <= values.size() ? &values[rows * w] : nullptr; }
  void commit_row() noexcept override { ++rows; }
  std::size_t width() const noexcept override { return w; }
  double at(std::size_t row, std::size_t col) const { return values[row * w + col]; }
};

std::size_t index_of(const std::vector<glove::sim::TruthColumn>& cols, const std::string& name) {
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i].name == name) return i;
  ADD_FAILURE() << "no truth column " << name;
  return 0;
}

// --record with the simulated glove: one truth row per read (= per loop tick), the truth of the newest
// sample read, from preallocated storage (nothing allocated on the loop thread).
TEST(SimRig, TruthRowsFollowTheGlovesReadsWithoutAllocating) {
  const scene::SceneSpec spec = scene::load_scene("scenes/tests/sim_truth.yaml");
  loop::CompileOptions co;
  co.duration_s = 1.0;
  const loop::Model m = loop::compile(spec, co);
  SimRig rig;
  std::unique_ptr<glove::GloveDriver> g = rig.add_glove(glove::make_sim_glove(spec, m));
  const std::vector<glove::sim::TruthColumn> cols = rig.truth_columns();
  ASSERT_EQ(cols.size(), 4u + 3u + 4u + 20u + 15u + 15u + 4u * 12u);
  VectorSink wrong(cols.size() - 1, 4);
  EXPECT_THROW(rig.record_truth(&wrong, m.loop.rate_hz), InputError) << "a sink of another width is refused";
  VectorSink sink(cols.size(), 400);
  rig.record_truth(&sink, m.loop.rate_hz);
  g->start();
  std::array<GloveFrame, 8> frames{};
  {
    hapticd::test::AllocCounter counter;
    for (int k = 0; k < 300; ++k) ASSERT_EQ(g->read(frames.data(), 8), 1) << "1 kHz glove, 1 kHz loop";
    EXPECT_EQ(counter.allocations(), 0u);
  }
  ASSERT_EQ(sink.rows, 300u);
  const std::size_t c_tick = index_of(cols, "tick"), c_sample = index_of(cols, "sample"), c_t = index_of(cols, "t_s"),
                    c_flex = index_of(cols, "index_proximal_flexion"), c_tip = index_of(cols, "p_P_tip_index_x_m"),
                    c_qw = index_of(cols, "q_WS_s0_w");
  glove::sim::SimTruth truth;
  const auto* sim = rig.glove();
  for (std::size_t r : {std::size_t{0}, std::size_t{137}, std::size_t{299}}) {
    EXPECT_EQ(sink.at(r, c_tick), static_cast<double>(r));
    EXPECT_EQ(sink.at(r, c_sample), static_cast<double>(r)) << "tick k reads sample k";
    EXPECT_DOUBLE_EQ(sink.at(r, c_t), static_cast<double>(r) / 1000.0);
    sim->truth_at(static_cast<double>(r) / 1000.0, truth);
    EXPECT_DOUBLE_EQ(sink.at(r, c_flex), truth.q(Finger::kIndex, hand::Dof::kBaseFlexion));
    EXPECT_NEAR(sink.at(r, c_tip), (truth.X_WP.inverse() * truth.p_W_tip[1]).x(), 1e-12);
    EXPECT_GE(sink.at(r, c_qw), 0.0) << "w >= 0";
  }
  // the motion moves the index: its flexion changes over the rows
  EXPECT_NE(sink.at(0, c_flex), sink.at(299, c_flex));
  // detached: no more rows
  rig.record_truth(nullptr, 0.0);
  g->read(frames.data(), 8);
  EXPECT_EQ(sink.rows, 300u);
  g->stop();
}

TEST(SimRig, LinkIsANoOpWithoutBothParts) {
  SimRig rig;
  rig.link_motors();  // nothing added
  EXPECT_EQ(rig.glove(), nullptr);
  EXPECT_EQ(rig.devices(), nullptr);
}

}  // namespace
}  // namespace hapticd::rig

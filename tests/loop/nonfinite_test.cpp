// ISSUE15 item 2: a NaN or Inf anywhere in a tick's state is a fault. For every stage of the pipeline,
// the stage is wrapped to write a non-finite value into its output for ten ticks, through the demo scene
// (sim glove, fusion, hand, contact with a mesh, a dynamic and a kinematic body, three devices). Checked
// per tick: the devices are neutral in that same tick (what the driver was sent), the flag names the
// stage, the `faults` and `devices_neutral` columns say so, the run recovers afterwards (or, where the
// README says so, stays neutral) and nothing allocates. The matrix is printed for the closing note.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "drivers/glove/sim/sim_glove.h"
#include "engine/app/run_summary.h"
#include "engine/device/device.h"
#include "engine/loop/runner.h"
#include "engine/scene/scene.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::loop {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint64_t kWarmTicks = 400;   // filters converge, first contacts (allocations) happen here
constexpr std::uint64_t kTicks = 400;       // the counted run
constexpr std::uint64_t kInjectFrom = 100;  // run-relative ticks [kInjectFrom, kInjectTo) are poisoned
constexpr std::uint64_t kInjectTo = 110;

// What the servos were last sent: neutral() or a command (itself neutral or not).
class ServoSpy final : public device::DeviceDriver {
 public:
  void start() override {}
  void stop() noexcept override {}
  void write(const device::ServoCommand& c) noexcept override { at_neutral = c.neutral; }
  void neutral() noexcept override { at_neutral = true; }
  device::DeviceHealth health() const noexcept override {
    device::DeviceHealth h;
    h.connected = true;
    return h;
  }
  std::string describe() const override { return "spy"; }
  bool at_neutral = true;
};

struct TickSeen {
  bool servos_neutral = false;
  int nonfinite_index = 0;
  std::string_view nonfinite_stage;
  const char* nonfinite_what = "";
  std::uint32_t faults = 0;
  double col_devices_neutral = -1.0;
  double col_nonfinite = -1.0;
  double force_N = 0.0;  // largest |f_F| sent to a device this tick
};

class Spy final : public TickSink {
 public:
  Spy(const Model& m, const ServoSpy& dev) : dev_(dev) {
    for (const Column& c : m.columns) {
      if (c.name == "devices_neutral") neutral_col_ = &c;
      if (c.name == "nonfinite_stage") nonfinite_col_ = &c;
    }
    seen.reserve(kTicks);
  }
  void on_tick(const Model& m, const Data& d) noexcept override {
    if (!counting || seen.size() >= kTicks) return;
    TickSeen t;
    t.servos_neutral = dev_.at_neutral;
    t.nonfinite_index = d.safety.nonfinite_stage_index;
    t.nonfinite_stage = d.safety.nonfinite_stage;
    t.nonfinite_what = d.safety.nonfinite_what;
    t.faults = d.safety.faults;
    if (neutral_col_) t.col_devices_neutral = neutral_col_->get(d, neutral_col_->arg);
    if (nonfinite_col_) t.col_nonfinite = nonfinite_col_->get(d, nonfinite_col_->arg);
    for (int k = 0; k < m.device.count; ++k)
      t.force_N = std::max(t.force_N, d.device.f_filtered_N[static_cast<size_t>(k)].norm());
    seen.push_back(t);
  }
  bool counting = false;
  std::vector<TickSeen> seen;

 private:
  const ServoSpy& dev_;
  const Column* neutral_col_ = nullptr;
  const Column* nonfinite_col_ = nullptr;
};

// ---- the injections: one per stage, written into what that stage produces
struct Injection {
  const char* stage;
  const char* poisoned;  // for the matrix
  void (*poison)(const Model&, Data&);
  bool before = false;                             // poison before the stage runs (its own algorithm spreads it)
  void (*restore)(const Model&, Data&) = nullptr;  // once, at kInjectTo (a client's next good value)
};

int g_pointer = -1, g_crate = -1;
Pose g_pointer_pose = Pose::Identity();

void p_calibrate(const Model&, Data& d) { d.fusion.sensors[0].acc_m_s2.x() = kNaN; }
void p_device_field(const Model&, Data& d) { d.fusion.sensors[1].mag_uT.z() = kInf; }
void p_fuse(const Model&, Data& d) { d.fusion.sensors[2].q_WS.x() = kNaN; }
void p_joint_heading(const Model&, Data& d) { d.hand.q_WS[3].w() = kNaN; }
void p_hand(const Model&, Data& d) {
  d.hand.pose.p_W_tip[1].x() = kNaN;
  d.render.in[1].p_W_tip.x() = kNaN;
}
void p_object_poses(const Model&, Data& d) {
  Pose X = g_pointer_pose;
  X.translation().x() = kNaN;
  d.render.world->set_kinematic_pose(g_pointer, X);
}
void r_object_poses(const Model&, Data& d) { d.render.world->set_kinematic_pose(g_pointer, g_pointer_pose); }
void p_script(const Model&, Data& d) { d.render.in[2].p_W_tip.y() = kInf; }
void p_proxies(const Model&, Data& d) {
  d.render.out[1].f_W.z() = kNaN;
  d.render.state[1].p_W_proxy.x() = kNaN;
}
void p_dynamics(const Model&, Data& d) {
  d.render.world->apply_force(g_crate, Vec3(kNaN, 0, 0), d.render.world->pose(g_crate).translation());
}
void p_device_forces(const Model&, Data& d) { d.device.f_F_N[0].z() = kNaN; }
void p_safety(const Model&, Data& d) { d.device.f_F_N[1].x() = kNaN; }
void p_device(const Model&, Data& d) { d.device.pulse_cmd_us[0][1] = kNaN; }

const Injection kInjections[] = {
    {"calibrate", "fusion.sensors[0].acc_m_s2 = NaN", &p_calibrate},
    {"remove_device_field", "fusion.sensors[1].mag_uT = Inf", &p_device_field},
    {"fuse", "fusion.sensors[2].q_WS = NaN", &p_fuse},
    {"joint_heading", "hand.q_WS[3] = NaN", &p_joint_heading},
    {"hand", "hand.pose.p_W_tip[1], render.in[1] = NaN", &p_hand},
    {"object_poses", "kinematic 'pointer' pose = NaN", &p_object_poses, false, &r_object_poses},
    {"fingertip_script", "render.in[2].p_W_tip = Inf", &p_script},
    {"proxies_and_force_law", "render.out[1].f_W, proxy state = NaN", &p_proxies},
    {"reactions_and_dynamics", "NaN force on dynamic 'crate', then step", &p_dynamics, true},
    {"device_forces", "device.f_F_N[0] = NaN", &p_device_forces},
    {"safety", "device.f_F_N[1] = NaN (after safety)", &p_safety},
    {"device", "device.pulse_cmd_us[0][1] = NaN", &p_device},
};

const Injection* g_inj = nullptr;
StageFn g_orig = nullptr;
bool g_armed = false;

void wrapped(const Model& m, Data& d) {
  const bool hit = g_armed && d.tick >= kInjectFrom && d.tick < kInjectTo;
  if (hit && g_inj->before) g_inj->poison(m, d);
  if (g_armed && d.tick == kInjectTo && g_inj->restore) g_inj->restore(m, d);
  g_orig(m, d);
  if (hit && !g_inj->before) g_inj->poison(m, d);
}

struct Outcome {
  std::string poisoned, flag, neutral_same_tick, after, allocations;
};
std::vector<std::pair<std::string, Outcome>> g_matrix;

class NonFinite : public ::testing::TestWithParam<int> {
 protected:
  static void TearDownTestSuite() {
    std::printf("\nNaN-injection matrix (demo scene, poisoned run ticks [%llu, %llu), %llu ticks counted):\n",
                static_cast<unsigned long long>(kInjectFrom), static_cast<unsigned long long>(kInjectTo),
                static_cast<unsigned long long>(kTicks));
    std::printf(
        "| # | stage | injected | flag (first non-finite stage) | devices neutral in that tick | afterwards | "
        "allocations |\n");
    std::printf("|---|---|---|---|---|---|---|\n");
    int i = 0;
    for (const auto& [stage, o] : g_matrix) {
      ++i;
      std::printf("| %d | %s | %s | %s | %s | %s | %s |\n", i, stage.c_str(), o.poisoned.c_str(), o.flag.c_str(),
                  o.neutral_same_tick.c_str(), o.after.c_str(), o.allocations.c_str());
    }
  }
};

TEST_P(NonFinite, DevicesNeutralInTheSameTickFlaggedAndRecovered) {
  const Injection& inj = kInjections[GetParam()];
  const scene::SceneSpec spec = scene::load_scene("scenes/demo.yaml");
  CompileOptions co;
  co.clock = ClockKind::kOffline;
  const Model m = compile(spec, co);
  Data d = make_data(m);
  g_pointer = d.render.world->find("pointer");
  g_crate = d.render.world->find("crate");
  ASSERT_GE(g_pointer, 0);
  ASSERT_GE(g_crate, 0);
  g_pointer_pose = d.render.world->pose(g_pointer);

  Pipeline p = default_pipeline();
  Stage* s = find_stage(p, inj.stage);
  ASSERT_NE(s, nullptr) << inj.stage;
  g_inj = &inj;
  g_orig = s->fn;
  s->fn = &wrapped;
  g_armed = false;

  glove::sim::SimGlove glove(m.hand, glove::sim::parse_sim_glove_options(spec.glove.options.as_strings()));
  glove.use_tick_clock(m.loop.rate_hz);
  glove.start();
  ServoSpy dev;
  Drivers drv{&glove, {&dev}};
  Spy spy(m, dev);
  TickSink* sinks[] = {&spy};
  Runner runner(m);
  RunOptions warm;
  warm.ticks = kWarmTicks;
  runner.run(d, p, drv, sinks, warm);
  ASSERT_EQ(d.safety.nonfinite_ticks, 0u) << "no non-finite value before the injection";

  RunOptions o;
  o.ticks = kTicks;
  spy.counting = true;
  g_armed = true;
  std::uint64_t allocations = 0;
  RunResult r;
  {
    hapticd::test::AllocCounter counter;
    r = runner.run(d, p, drv, sinks, o);
    allocations = counter.allocations();
  }
  g_armed = false;
  glove.stop();
  const bool stays = std::string(inj.stage) == "reactions_and_dynamics";
  // A NaN body makes Bullet move its broadphase proxy (btDbvt::insert allocates once): inside the contact
  // module, and unreachable from the other stages, whose guards stop a NaN before it reaches Bullet.
  if (stays)
    EXPECT_LE(allocations, 1u);
  else
    EXPECT_EQ(allocations, 0u);
  ASSERT_EQ(spy.seen.size(), kTicks);

  const auto& seen = spy.seen;
  const TickSeen& before = seen[kInjectFrom - 1];
  EXPECT_FALSE(before.servos_neutral) << "the devices act before the injection (else the test proves nothing)";
  EXPECT_EQ(before.nonfinite_index, 0);
  EXPECT_EQ(before.col_devices_neutral, 0.0);

  int neutral_in_tick = 0;
  for (std::uint64_t t = kInjectFrom; t < kInjectTo; ++t) {
    const TickSeen& x = seen[t];
    EXPECT_TRUE(x.servos_neutral) << inj.stage << " tick " << t;
    EXPECT_EQ(x.nonfinite_stage, inj.stage) << "tick " << t;
    EXPECT_TRUE(x.faults & device::kFaultNonFinite) << "tick " << t;
    EXPECT_EQ(x.col_devices_neutral, 1.0) << "tick " << t;
    EXPECT_EQ(x.col_nonfinite, static_cast<double>(x.nonfinite_index));
    EXPECT_GT(x.nonfinite_index, 0);
    if (x.servos_neutral) ++neutral_in_tick;
  }
  EXPECT_EQ(r.nonfinite_tick, kInjectFrom) << "counted over the run: the first";
  EXPECT_EQ(r.nonfinite_stage, inj.stage);
  std::ostringstream summary;
  print_summary(summary, m, r, RunReport{});
  EXPECT_NE(summary.str().find("  non-finite    NaN/Inf on " + std::to_string(r.nonfinite_ticks) +
                               " ticks, first at tick 100 in " + inj.stage + " ("),
            std::string::npos)
      << summary.str();
  EXPECT_EQ(std::string(r.nonfinite_what), std::string(seen[kInjectFrom].nonfinite_what));

  // afterwards: the first tick at which the devices act again, with no non-finite value from then on
  std::uint64_t resumed = 0;
  std::uint64_t nonfinite_after = 0;
  for (std::uint64_t t = kInjectTo; t < kTicks; ++t) {
    if (seen[t].nonfinite_index != 0) ++nonfinite_after;
    if (resumed == 0 && !seen[t].servos_neutral) resumed = t;
  }
  Outcome out;
  out.poisoned = inj.poisoned;
  out.flag = std::string(seen[kInjectFrom].nonfinite_stage) + " (" + std::to_string(seen[kInjectFrom].nonfinite_index) +
             "): " + r.nonfinite_what;
  out.neutral_same_tick = std::to_string(neutral_in_tick) + "/" + std::to_string(kInjectTo - kInjectFrom) + " ticks";
  out.allocations = std::to_string(allocations);
  if (stays) {
    // the dynamic body's state is Bullet's: not reset; neutral for the rest of the run (README "Faults")
    EXPECT_EQ(resumed, 0u);
    for (std::uint64_t t = kInjectTo; t < kTicks; ++t) EXPECT_TRUE(seen[t].servos_neutral) << t;
    out.after = "stays neutral (body state not reset; " + std::to_string(nonfinite_after) +
                " more flagged ticks; Bullet's broadphase allocates when the body's AABB turns NaN)";
  } else {
    EXPECT_EQ(nonfinite_after, 0u) << "the guard's reset leaves nothing non-finite behind";
    EXPECT_GT(resumed, 0u) << "the devices act again";
    EXPECT_LE(resumed, kInjectTo + 60) << "within three servo frames";
    out.after = resumed ? "recovers: devices act again " + std::to_string(resumed - kInjectTo + 1) +
                              " ticks later, no NaN after"
                        : "did not recover";
  }
  g_matrix.emplace_back(inj.stage, out);
}

INSTANTIATE_TEST_SUITE_P(EveryStage, NonFinite, ::testing::Range(0, 12), [](const ::testing::TestParamInfo<int>& i) {
  return std::string(kInjections[i.param].stage);
});

// `filter: hand`: the joint filter keeps its joints from tick to tick, so a NaN in them (whatever put it
// there) would stay. The joint_heading guard starts it again from gravity: the hand is tracked again
// within a few ticks, with finite joints.
bool g_poison_joints = false;
void poison_joint_filter_once(const Model& m, Data& d) {
  g_orig(m, d);
  if (g_poison_joints) d.hand.joint_filter.q.rad[4] = kNaN;
  g_poison_joints = false;
}

TEST(NonFiniteHandFilter, ANaNInTheJointFilterStartsItAgainFromGravity) {
  const scene::SceneSpec spec = scene::load_scene("scenes/tests/natural_2min_devices.yaml");
  CompileOptions co;
  co.clock = ClockKind::kOffline;
  const Model m = compile(spec, co);
  Data d = make_data(m);
  Pipeline p = default_pipeline();
  Stage* joint_heading = find_stage(p, "joint_heading");
  ASSERT_NE(joint_heading, nullptr);
  g_orig = joint_heading->fn;
  joint_heading->fn = &poison_joint_filter_once;
  glove::sim::SimGlove glove(m.hand, glove::sim::parse_sim_glove_options(spec.glove.options.as_strings()));
  glove.use_tick_clock(m.loop.rate_hz);
  glove.start();
  Drivers drv{&glove, {}};
  Runner runner(m);
  RunOptions o;
  o.ticks = 300;
  runner.run(d, p, drv, {}, o);
  ASSERT_TRUE(d.hand.joint_filter_on);
  ASSERT_TRUE(d.hand_valid);
  o.ticks = 1;
  g_poison_joints = true;
  const RunResult hit = runner.run(d, p, drv, {}, o);
  EXPECT_EQ(hit.nonfinite_ticks, 1u);
  EXPECT_FALSE(d.hand.joint_filter.started) << "the guard put the joint filter back to its start";
  o.ticks = 50;
  runner.run(d, p, drv, {}, o);
  EXPECT_TRUE(d.hand_valid);
  EXPECT_TRUE(d.hand.joint_filter.started);
  for (double q : d.hand.joint_filter.q.rad) EXPECT_TRUE(std::isfinite(q));
  for (double q : d.hand.q.rad) EXPECT_TRUE(std::isfinite(q));
}

// What the guards cost per tick on the demo scene (12 sensors, 3 fingers, 3 devices, 2 moving bodies):
// printed for the closing note; bounded at 5 % of the 1 ms period.
TEST(NonFiniteGuards, CostLittlePerTick) {
  const scene::SceneSpec spec = scene::load_scene("scenes/demo.yaml");
  CompileOptions co;
  co.clock = ClockKind::kOffline;
  const Model m = compile(spec, co);
  Data d = make_data(m);
  glove::sim::SimGlove glove(m.hand, glove::sim::parse_sim_glove_options(spec.glove.options.as_strings()));
  glove.use_tick_clock(m.loop.rate_hz);
  glove.start();
  Drivers drv{&glove, {}};
  Runner runner(m);
  RunOptions warm;
  warm.ticks = 300;
  runner.run(d, default_pipeline(), drv, {}, warm);
  glove.stop();
  const Pipeline p = default_pipeline();
  constexpr int kReps = 20000;
  const auto t0 = std::chrono::steady_clock::now();
  int findings = 0;
  for (int i = 0; i < kReps; ++i) {
    for (const Stage& s : p.sense) findings += s.guard != nullptr && s.guard(m, d) != nullptr ? 1 : 0;
    for (const Stage& s : p.act) findings += s.guard != nullptr && s.guard(m, d) != nullptr ? 1 : 0;
  }
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / kReps;
  std::printf("finiteness guards: %.0f ns per tick (all 12 stages, demo scene)\n", ns);
  EXPECT_EQ(findings, 0);
  EXPECT_LT(ns, 50000.0);
}

// Tracking lost until proven otherwise (ISSUE15 row 18): with a glove that has delivered nothing, the
// loop counts tracking as lost and the devices are neutral from tick 0, whatever the driver reports.
class SilentGlove final : public glove::GloveDriver {
 public:
  void start() override {}
  void stop() noexcept override {}
  int read(GloveFrame*, int) noexcept override { return 0; }
  glove::GloveHealth health() const noexcept override {
    glove::GloveHealth h;
    h.connected = true;
    h.tracking_lost = false;  // a driver still inside its first-frame timeout
    return h;
  }
  std::string describe() const override { return "silent"; }
};

TEST(TrackingUntilProven, NoFrameYetIsLostAndNeutralFromTickZero) {
  const scene::SceneSpec spec = scene::load_scene("scenes/demo.yaml");
  CompileOptions co;
  co.clock = ClockKind::kOffline;
  const Model m = compile(spec, co);
  ASSERT_TRUE(m.hand_tracked);
  Data d = make_data(m);
  SilentGlove glove;
  ServoSpy dev;
  Drivers drv{&glove, {&dev}};
  Spy spy(m, dev);
  spy.counting = true;
  TickSink* sinks[] = {&spy};
  Runner runner(m);
  RunOptions o;
  o.ticks = 100;
  const RunResult r = runner.run(d, default_pipeline(), drv, sinks, o);
  ASSERT_EQ(spy.seen.size(), 100u);
  for (std::uint64_t t = 0; t < 100; ++t) {
    EXPECT_TRUE(spy.seen[t].servos_neutral) << t;
    EXPECT_TRUE(spy.seen[t].faults & device::kFaultTrackingLost) << t;
    EXPECT_EQ(spy.seen[t].col_devices_neutral, 1.0) << t;
  }
  EXPECT_EQ(r.tracking_lost_ticks, 100u);
  EXPECT_FALSE(d.tracking_proven);
}

}  // namespace
}  // namespace hapticd::loop

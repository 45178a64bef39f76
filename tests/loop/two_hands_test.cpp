// Two hands in one scene and one loop (data.h "hands", step.h, runner.h): one contact world that both
// hands' proxies touch and that steps once per tick under both hands' reactions; each hand its own
// commands; the whole two-hand tick with simulated gloves and devices allocates nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "drivers/device/factory.h"
#include "drivers/glove/sim/sim_glove.h"
#include "engine/core/error.h"
#include "engine/loop/runner.h"
#include "engine/loop/step.h"
#include "engine/scene/scene.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::loop {
namespace {

// One Model per hand of the scene, and their Data (one world).
struct Hands {
  std::vector<std::unique_ptr<Model>> models;
  std::vector<const Model*> ptrs;
  std::vector<Data> data;
  explicit Hands(const scene::SceneSpec& spec, const CompileOptions& co = {}) {
    for (int h = 0; h < spec.hand_count(); ++h) {
      models.push_back(std::make_unique<Model>(compile(scene::one_hand(spec, h), co)));
      ptrs.push_back(models.back().get());
    }
    data = make_data(ptrs);
  }
};

// A light crate (10 g) on a frictionless-enough table; each hand's index fingertip comes in along x
// over 0.1 s to 3 mm inside one face of the crate (hand 0 from −x, hand 1 from +x), or stays away.
constexpr const char* kCrateScene =
    "format: hapticd-scene/1\n"
    "materials: {default: {stiffness: 300, damping: 0, static_friction: 0, dynamic_friction: 0}}\n"
    "entities:\n"
    "  - name: table\n"
    "    collider: {type: box, half_extents: [0.3, 0.3, 0.01]}\n"
    "    transform: {position: [0, 0, 0.74]}\n"
    "  - name: crate\n"
    "    collider: {type: box, half_extents: [0.02, 0.02, 0.02]}\n"
    "    transform: {position: [0, 0, 0.77]}\n"
    "    rigid_body: {type: dynamic, mass: 0.01}\n"
    "hands:\n"
    "  - hand: {side: right}\n"
    "    devices: [{finger: index, driver: sim}]\n"
    "  - hand: {side: left}\n"
    "    devices: [{finger: index, driver: sim}]\n"
    "loop: {rate_hz: 1000, clock: offline, duration_s: 1}\n";

bool g_second_hand_pushes = true;  // what the fake hand stage does with hand 1 (set per run)

// Replaces the hand stage: the index fingertip of each hand where the test wants it.
void fake_hand(const Model& m, Data& d) {
  const double ramp = std::min(1.0, d.t_s / 0.1);
  const double reach_m = 0.02 + m.render.model.params.tip_radius_m + 0.005 - 0.008 * ramp;  // 5 mm outside → 3 mm in
  render::FingerInput& in = d.render.in[static_cast<size_t>(Finger::kIndex)];
  in.active = in.valid = true;
  in.q_W_tip = Quat::Identity();
  if (d.hand_index == 0) {
    in.p_W_tip = Vec3(-reach_m, 0.0, 0.77);
  } else {
    in.p_W_tip = g_second_hand_pushes ? Vec3(reach_m, 0.0, 0.77) : Vec3(0.2, 0.2, 0.9);
  }
}

// The crate's pose after `ticks` ticks with one hand (the scene's first) or both.
Pose crate_after(int hands, bool second_pushes, int ticks) {
  const scene::SceneSpec spec = scene::parse_scene(kCrateScene, "inline.yaml", ".");
  Hands h(hands == 2 ? spec : scene::one_hand(spec, 0));
  Pipeline p = default_pipeline();
  find_stage(p, "hand")->fn = &fake_hand;
  g_second_hand_pushes = second_pushes;
  std::vector<Data*> ds;
  for (Data& d : h.data) ds.push_back(&d);
  for (int k = 0; k < ticks; ++k) {
    for (Data* d : ds) {
      d->tick = static_cast<std::uint64_t>(k);
      d->t_s = k * h.models[0]->dt_s;
      step_sense(p, *h.models[0], *d);
    }
    step_act(p, h.ptrs, ds);
  }
  const int crate = h.models[0]->render.collider_of_entity[1];
  return h.data[0].render.world->pose(crate);
}

TEST(TwoHands, TheSharedWorldStepsOncePerTickUnderBothHandsForces) {
  constexpr int kTicks = 300;
  const Pose one = crate_after(1, false, kTicks);
  const Pose two_one_pushing = crate_after(2, false, kTicks);
  const Pose two_pushing = crate_after(2, true, kTicks);
  const double start_x = 0.0;
  const double pushed_x = one.translation().x() - start_x;
  // one hand pushes the crate away along +x
  EXPECT_GT(pushed_x, 0.001);
  // a second hand that touches nothing changes nothing: the world stepped once per tick, not twice
  EXPECT_EQ(two_one_pushing.translation(), one.translation());
  EXPECT_EQ(two_one_pushing.linear(), one.linear());
  // both hands press from opposite sides: the crate is held between them (its x moves a tenth as far)
  EXPECT_LT(std::abs(two_pushing.translation().x() - start_x), 0.1 * pushed_x);
}

TEST(TwoHands, EachHandTakesItsWristPoseAndTheFirstAppliesObjectCommandsOnce) {
  const scene::SceneSpec spec = scene::parse_scene(kCrateScene, "inline.yaml", ".");
  Hands h(spec);
  EXPECT_EQ(h.data[1].render.world, h.data[0].render.world);  // one world
  EXPECT_EQ(h.data[0].hand_count, 2);
  EXPECT_EQ(h.data[1].hand_index, 1);
  const Vec3 first_wrist = h.data[0].hand.p_W_wrist;
  CommandQueue q(8);
  Command wrist;
  wrist.type = CommandType::kWristPose;
  wrist.hand = 1;
  wrist.p_W = {0.1, 0.2, 0.9};
  ASSERT_TRUE(q.try_push(wrist));
  Command remove;
  remove.type = CommandType::kRemoveEntity;
  remove.target = 1;  // the crate
  ASSERT_TRUE(q.try_push(remove));
  RunOptions o;
  o.ticks = 3;
  o.commands = &q;
  std::vector<HandRun> runs;
  for (size_t i = 0; i < 2; ++i) runs.push_back({h.ptrs[i], &h.data[i], nullptr, {}});
  Runner runner(*h.models[0]);
  const RunResult r = runner.run(runs, default_pipeline(), o);
  EXPECT_EQ(r.ticks, 3u);
  EXPECT_EQ(h.data[1].hand.p_W_wrist, Vec3(0.1, 0.2, 0.9));
  EXPECT_EQ(h.data[0].hand.p_W_wrist, first_wrist);  // the other hand's command
  const int crate = h.models[0]->render.collider_of_entity[1];
  EXPECT_FALSE(h.data[0].render.world->active(crate));
  // applied by the first hand: a second application would have been refused (the crate was gone)
  EXPECT_EQ(h.data[0].commands_total, 2u);
  EXPECT_EQ(h.data[1].commands_total, 2u);  // seen by both
}

TEST(TwoHands, SceneRules) {
  const std::string base = kCrateScene;
  auto parse = [](const std::string& yaml) { return scene::parse_scene(yaml, "inline.yaml", "."); };
  const scene::SceneSpec two = parse(base);
  ASSERT_EQ(two.hand_count(), 2);
  EXPECT_EQ(two.hand.side, HandSide::kRight);
  EXPECT_EQ(scene::one_hand(two, 1).hand.side, HandSide::kLeft);
  EXPECT_EQ(scene::one_hand(two, 1).devices.size(), 1u);
  EXPECT_THROW(scene::one_hand(two, 2), InputError);
  auto error_of = [&](const std::string& yaml) -> std::string {
    try {
      parse(yaml);
    } catch (const scene::SceneError& e) {
      return e.what();
    }
    return "";
  };
  std::string same = base;
  same.replace(same.find("side: left"), 10, "side: right");
  EXPECT_NE(error_of(same).find("need different sides"), std::string::npos) << error_of(same);
  std::string top_level = base;
  top_level.replace(top_level.find("hands:\n"), 7, "hand: {side: right}\nhands:\n");
  EXPECT_NE(error_of(top_level).find("gives each hand its own 'hand'"), std::string::npos) << error_of(top_level);
  std::string three = base;
  three.replace(three.find("loop:"), 5, "  - hand: {side: left}\nloop:");
  EXPECT_NE(error_of(three).find("one or two hands"), std::string::npos) << error_of(three);
  std::string no_side = base;
  no_side.replace(no_side.find("  - hand: {side: left}\n"), 23, "  - glove: {driver: sim}\n");
  EXPECT_NE(error_of(no_side).find("missing required key"), std::string::npos) << error_of(no_side);
}

// The two-hand demo scene through the runner: two simulated gloves (12 sensors each), two filters, both
// hands' thumb and index fingertips on the tray, four devices on two simulated drivers; 1000 ticks
// allocate nothing, and both hands press the one tray.
// scenes/two_hands.yaml with its simulated gloves and devices, ready to run.
struct TwoHandRig {
  Hands h;
  std::vector<std::unique_ptr<glove::sim::SimGlove>> gloves;
  std::vector<std::unique_ptr<device::DeviceDriver>> devices;
  std::vector<Drivers> drivers{2};
  std::vector<HandRun> runs;
  static CompileOptions offline() {
    CompileOptions co;
    co.clock = ClockKind::kOffline;
    return co;
  }
  explicit TwoHandRig(const scene::SceneSpec& spec) : h(spec, offline()) {
    for (size_t i = 0; i < 2; ++i) {
      const scene::SceneSpec hs = scene::one_hand(spec, static_cast<int>(i));
      gloves.push_back(std::make_unique<glove::sim::SimGlove>(
          h.models[i]->hand, glove::sim::parse_sim_glove_options(hs.glove.options.as_strings())));
      gloves.back()->use_tick_clock(h.models[i]->loop.rate_hz);
      gloves.back()->start();
      devices.push_back(device::make_device_driver("sim", h.models[i]->device, h.models[i]->dt_s));
      devices.back()->start();
      drivers[i] = {gloves.back().get(), {devices.back().get()}};
      runs.push_back({h.ptrs[i], &h.data[i], &drivers[i], {}});
    }
  }
  ~TwoHandRig() {
    for (auto& d : devices) d->stop();
    for (auto& g : gloves) g->stop();
  }
};

RunOptions ticks(std::uint64_t n, bool parallel) {
  RunOptions o;
  o.ticks = n;
  o.parallel_hands = parallel;
  return o;
}

TEST(TwoHands, TheDemoScenesTickAllocatesNothingAndBothHandsPressTheTray) {
  TwoHandRig rig(scene::load_scene("scenes/two_hands.yaml"));
  Runner runner(*rig.h.models[0]);
  runner.run(rig.runs, default_pipeline(), ticks(500, false));  // filters start, first contacts
  RunResult r;
  {
    hapticd::test::AllocCounter counter;
    r = runner.run(rig.runs, default_pipeline(), ticks(1000, false));
    EXPECT_EQ(counter.allocations(), 0u);
  }
  EXPECT_EQ(r.ticks, 1000u);
  EXPECT_EQ(r.device_drivers, 2);
  const int tray = rig.h.models[0]->render.collider_of_entity[2];
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(rig.h.data[i].hand_valid) << "hand " << i;
    const render::FingerOutput& index = rig.h.data[i].render.out[static_cast<size_t>(Finger::kIndex)];
    EXPECT_TRUE(index.contact) << "hand " << i;
    EXPECT_EQ(index.collider, tray) << "hand " << i;
    EXPECT_GT(index.f_W.z(), 0.2) << "hand " << i;  // the tray pushes the finger up
  }
}

TEST(TwoHands, TheSecondHandOnTheWorkerGivesTheSameNumbersAndAllocatesNothing) {
  // the same two runs (500 ticks, then 1000), both sense halves on the loop thread, and the second on the
  // Runner's worker thread: every hand's orientations, joints, fingertip forces and servo angles bit for bit
  const scene::SceneSpec spec = scene::load_scene("scenes/two_hands.yaml");
  TwoHandRig serial(spec), parallel(spec);
  Runner serial_runner(*serial.h.models[0]), parallel_runner(*parallel.h.models[0]);
  serial_runner.run(serial.runs, default_pipeline(), ticks(500, false));
  serial_runner.run(serial.runs, default_pipeline(), ticks(1000, false));
  parallel_runner.run(parallel.runs, default_pipeline(), ticks(500, true));  // makes the worker
  RunResult r;
  {
    hapticd::test::AllocCounter counter;
    r = parallel_runner.run(parallel.runs, default_pipeline(), ticks(1000, true));
    EXPECT_EQ(counter.allocations(), 0u);
  }
  EXPECT_TRUE(r.parallel_hands);
  EXPECT_EQ(r.worker_jobs + r.worker_jobs_taken_back, 2000u);  // read + sense, proxies
  if (loop::usable_cpus() >= 2) {
    EXPECT_GT(r.worker_jobs, 0u);
  }
  for (size_t i = 0; i < 2; ++i) {
    const Data& a = serial.h.data[i];
    const Data& b = parallel.h.data[i];
    ASSERT_EQ(a.tick, b.tick);
    for (int s = 0; s < serial.h.models[i]->fusion.sensor_count; ++s) {
      const auto ss = static_cast<size_t>(s);
      EXPECT_TRUE(a.fusion.sensors[ss].q_WS.coeffs() == b.fusion.sensors[ss].q_WS.coeffs())
          << "hand " << i << " sensor " << s;
    }
    EXPECT_TRUE(a.hand.q.rad == b.hand.q.rad) << "hand " << i;
    for (size_t f = 0; f < kNumFingers; ++f)
      EXPECT_TRUE(a.render.out[f].f_W == b.render.out[f].f_W) << "hand " << i << " finger " << f;
    EXPECT_TRUE(a.device.servo_angle_rad == b.device.servo_angle_rad) << "hand " << i;
  }
}

}  // namespace
}  // namespace hapticd::loop

// The watchdog policy (engine/loop/watchdog.h) on its own and in the runner, with a fake clock whose
// time jumps on chosen ticks (a stall), so deadline misses happen exactly where the test puts them.
#include "engine/loop/watchdog.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "engine/loop/runner.h"
#include "engine/scene/scene.h"
#include "tests/support/alloc_counter.h"
#include "tests/support/fake_drivers.h"

namespace hapticd::loop {
namespace {

// ---- the class alone

TEST(Watchdog, TripsOnTheNthConsecutiveMissOnly) {
  Watchdog w({.misses = 3}, 1000.0);
  EXPECT_EQ(w.update(true, 0), Watchdog::Event::kNone);
  EXPECT_EQ(w.update(true, 1), Watchdog::Event::kNone);
  EXPECT_EQ(w.update(false, 2), Watchdog::Event::kNone) << "a good tick resets the streak";
  EXPECT_EQ(w.update(true, 3), Watchdog::Event::kNone);
  EXPECT_EQ(w.update(true, 4), Watchdog::Event::kNone);
  EXPECT_FALSE(w.holding());
  EXPECT_EQ(w.update(true, 5), Watchdog::Event::kTripped);
  EXPECT_TRUE(w.holding());
  EXPECT_EQ(w.force_scale(), 0.0);
  EXPECT_EQ(w.trips(), 1u);
  EXPECT_EQ(w.trip_ticks()[0], 5u);
  EXPECT_EQ(w.misses(), 5u);
  EXPECT_EQ(w.longest_streak(), 3u);
}

TEST(Watchdog, RecoversAfterTheStablePeriodWithALinearRamp) {
  // 1 kHz: stable 10 ticks, ramp 4 ticks
  Watchdog w({.misses = 1, .policy = WatchdogPolicy::kRecover, .stable_s = 0.010, .ramp_s = 0.004, .max_trips = 3},
             1000.0);
  ASSERT_EQ(w.update(true, 0), Watchdog::Event::kTripped);
  for (std::uint64_t t = 1; t < 10; ++t) ASSERT_EQ(w.update(false, t), Watchdog::Event::kNone) << t;
  EXPECT_EQ(w.update(true, 10), Watchdog::Event::kNone) << "a miss while holding restarts the stable period";
  for (std::uint64_t t = 11; t < 20; ++t) ASSERT_EQ(w.update(false, t), Watchdog::Event::kNone) << t;
  EXPECT_TRUE(w.holding());
  EXPECT_EQ(w.update(false, 20), Watchdog::Event::kRecovered);
  EXPECT_FALSE(w.holding());
  std::vector<double> scale;
  for (std::uint64_t t = 21; t < 27; ++t) {
    scale.push_back(w.force_scale());
    w.update(false, t);
  }
  EXPECT_DOUBLE_EQ(scale[0], 0.2);
  EXPECT_DOUBLE_EQ(scale[1], 0.4);
  EXPECT_DOUBLE_EQ(scale[3], 0.8);
  EXPECT_DOUBLE_EQ(scale[4], 1.0);
  EXPECT_DOUBLE_EQ(scale[5], 1.0);
  EXPECT_EQ(w.state(), Watchdog::State::kArmed);
  EXPECT_EQ(w.recoveries(), 1u);
  EXPECT_EQ(w.recover_ticks()[0], 20u);
}

// A loaded machine misses now and then: isolated misses do not hold the devices at neutral for ever,
// a streak of half the trip limit restarts the stable period.
TEST(Watchdog, OnlyAStreakOfHalfAStallRestartsTheStablePeriod) {
  Watchdog w({.misses = 10, .policy = WatchdogPolicy::kRecover, .stable_s = 0.010, .ramp_s = 0.0, .max_trips = 3},
             1000.0);
  for (std::uint64_t t = 0; t < 10; ++t) w.update(true, t);
  ASSERT_TRUE(w.holding());
  std::uint64_t t = 10;
  for (int i = 0; i < 4; ++i, ++t) ASSERT_EQ(w.update(i % 2 == 0, t), Watchdog::Event::kNone);  // 2 isolated misses
  for (int i = 0; i < 4; ++i, ++t) ASSERT_EQ(w.update(true, t), Watchdog::Event::kNone);  // a streak of 4: counted
  ASSERT_EQ(w.update(true, t++), Watchdog::Event::kNone) << "the 5th in a row restarts the period";
  for (int i = 0; i < 9; ++i, ++t) ASSERT_EQ(w.update(false, t), Watchdog::Event::kNone) << t;
  EXPECT_EQ(w.update(false, t), Watchdog::Event::kRecovered) << "10 ticks after the streak of 5";
}

TEST(Watchdog, LatchesOnMaxTrips) {
  Watchdog w({.misses = 1, .policy = WatchdogPolicy::kRecover, .stable_s = 0.002, .ramp_s = 0.0, .max_trips = 2},
             1000.0);
  EXPECT_EQ(w.update(true, 0), Watchdog::Event::kTripped);
  EXPECT_EQ(w.update(false, 1), Watchdog::Event::kNone);
  EXPECT_EQ(w.update(false, 2), Watchdog::Event::kRecovered);
  EXPECT_EQ(w.force_scale(), 1.0) << "ramp 0: a step";
  EXPECT_EQ(w.update(true, 3), Watchdog::Event::kLatched);
  for (std::uint64_t t = 4; t < 100; ++t) ASSERT_EQ(w.update(false, t), Watchdog::Event::kNone);
  EXPECT_TRUE(w.latched());
  EXPECT_TRUE(w.holding());
  EXPECT_EQ(w.latch_tick(), 3u);
  EXPECT_EQ(w.trips(), 2u);
}

TEST(Watchdog, PolicyLatchNeverRecovers) {
  Watchdog w({.misses = 2, .policy = WatchdogPolicy::kLatch, .stable_s = 0.001, .ramp_s = 0.0, .max_trips = 5}, 1000.0);
  w.update(true, 0);
  EXPECT_EQ(w.update(true, 1), Watchdog::Event::kLatched);
  for (std::uint64_t t = 2; t < 5000; ++t) ASSERT_EQ(w.update(false, t), Watchdog::Event::kNone);
  EXPECT_EQ(w.recoveries(), 0u);
  EXPECT_EQ(w.force_scale(), 0.0);
}

// ---- in the runner: a fake clock, a stage that stalls it on chosen ticks, a constant force

class FakeClock final : public TickClock {
 public:
  std::uint64_t now_ns() noexcept override { return t_ns; }
  void wait_until_ns(std::uint64_t t, std::uint64_t) noexcept override { t_ns = std::max(t_ns, t); }
  std::uint64_t t_ns = 1'000'000'000;
};

FakeClock* g_clock = nullptr;
std::set<std::uint64_t> g_stall_ticks;  // filled before the run (no allocation inside it)
// stands in for proxies_and_force_law: 1 N on every finger, and a 1.5-period stall on the chosen ticks
void force_and_stall(const Model& m, Data& d) {
  for (auto& out : d.render.out) out.f_G = Vec3(0.0, 0.0, 1.0);
  if (g_stall_ticks.count(d.tick) != 0) g_clock->t_ns += m.period_ns * 3 / 2;
}

// what each tick left: the device force, whether the devices were held, neutral() calls so far
struct Trace final : TickSink {
  explicit Trace(std::size_t ticks, const test::FakeDeviceDriver* device) : dev(device) {
    force.reserve(ticks);
    hold.reserve(ticks);
    neutrals.reserve(ticks);
  }
  void on_tick(const Model&, const Data& d) noexcept override {
    force.push_back(-d.device.f_F_N[0].z());
    hold.push_back(d.safety.hold_neutral);
    neutrals.push_back(dev->neutrals);
    if (counter != nullptr) allocations = counter->allocations();
  }
  const test::FakeDeviceDriver* dev;
  std::vector<double> force;
  std::vector<bool> hold;
  std::vector<int> neutrals;
  const test::AllocCounter* counter = nullptr;  // set: allocations made up to the last tick's snapshot
  std::uint64_t allocations = 0;
};

// Scripted fingertips, no glove: with a glove and no frames, tracking would count as lost and the devices
// would be neutral for reasons other than the watchdog.
Model scene_model(const std::string& watchdog) {
  const std::string yaml = R"(format: hapticd-scene/1
name: watchdog
devices:
  - {finger: index, driver: sim, max_force_n: 2}
glove: {driver: none}
script:
  index:
    waypoints:
      - {t_s: 0.0, position: [0, 0, 0.05]}
loop: {rate_hz: 1000, clock: realtime, duration_s: 1, watchdog: )" +
                           watchdog + "}\n";
  return compile(scene::parse_scene(yaml, "scene.yaml", ".", {false}));
}

struct WatchdogRun {
  test::FakeDeviceDriver dev;
  Trace trace{1000, &dev};
  RunResult r;
  std::uint64_t allocations = 0;
};

void run(const Model& m, std::set<std::uint64_t> stalls, WatchdogRun& out) {
  Data d = make_data(m);
  Pipeline p = default_pipeline();
  find_stage(p, "proxies_and_force_law")->fn = &force_and_stall;
  FakeClock clock;
  g_clock = &clock;
  g_stall_ticks = std::move(stalls);
  Drivers drv{nullptr, {&out.dev}};
  TickSink* sinks[] = {&out.trace};
  RunOptions o;
  o.clock = &clock;
  Runner runner(m);
  test::AllocCounter counter;
  out.trace.counter = &counter;
  out.r = runner.run(d, p, drv, sinks, o);
  out.allocations = out.trace.allocations;  // the ticks only (reporting a latch afterwards may allocate)
}

std::set<std::uint64_t> stall(std::uint64_t first, std::uint64_t n) {
  std::set<std::uint64_t> s;
  for (std::uint64_t t = first; t < first + n; ++t) s.insert(t);
  return s;
}

TEST(WatchdogRunner, TripPutsDevicesNeutralInThatTickThenRecoversWithARamp) {
  const Model m = scene_model("{misses: 5, policy: recover, stable_s: 0.1, ramp_s: 0.05, max_trips: 3}");
  WatchdogRun x;
  run(m, stall(100, 5), x);
  ASSERT_EQ(x.r.ticks, 1000u);
  EXPECT_EQ(x.r.deadline_misses, 5u);
  EXPECT_EQ(x.r.watchdog_trips, 1u);
  EXPECT_EQ(x.r.trip_ticks[0], 104u) << "the 5th consecutive miss";
  EXPECT_EQ(x.trace.neutrals[103], 0);
  EXPECT_EQ(x.trace.neutrals[104], 1) << "neutral sent in the tripping tick";
  EXPECT_DOUBLE_EQ(x.trace.force[103], 1.0);
  // held for the stable period (100 ticks without a miss: 105..204), force 0
  for (std::uint64_t t = 105; t <= 204; ++t) {
    EXPECT_TRUE(x.trace.hold[t]) << t;
    EXPECT_EQ(x.trace.force[t], 0.0) << t;
  }
  EXPECT_EQ(x.r.watchdog_recoveries, 1u);
  EXPECT_EQ(x.r.recovered_ticks[0], 204u);
  // the ramp: 50 ticks, linear, strictly rising, then full force
  EXPECT_FALSE(x.trace.hold[205]);
  EXPECT_NEAR(x.trace.force[205], 1.0 / 51.0, 1e-12);
  for (std::uint64_t t = 206; t <= 254; ++t) {
    EXPECT_NEAR(x.trace.force[t] - x.trace.force[t - 1], 1.0 / 51.0, 1e-12) << t;
  }
  EXPECT_DOUBLE_EQ(x.trace.force[255], 1.0);
  EXPECT_DOUBLE_EQ(x.trace.force[999], 1.0);
  EXPECT_EQ(x.trace.neutrals[999], 1);
  EXPECT_FALSE(x.r.watchdog_latched);
  EXPECT_FALSE(x.r.devices_neutral);
  EXPECT_EQ(x.r.watchdog_neutral_ticks, 100u);
  EXPECT_GT(x.dev.writes, 0);
  EXPECT_EQ(x.allocations, 0u) << "trips and recoveries allocate nothing";
}

TEST(WatchdogRunner, LatchesForTheRestOfTheRunAfterMaxTrips) {
  const Model m = scene_model("{misses: 5, stable_s: 0.1, ramp_s: 0.05, max_trips: 3}");
  WatchdogRun x;
  std::set<std::uint64_t> s = stall(100, 5);
  s.merge(stall(300, 5));
  s.merge(stall(500, 5));
  run(m, s, x);
  EXPECT_EQ(x.r.watchdog_trips, 3u);
  EXPECT_EQ(x.r.trip_ticks[0], 104u);
  EXPECT_EQ(x.r.trip_ticks[1], 304u);
  EXPECT_EQ(x.r.trip_ticks[2], 504u);
  EXPECT_EQ(x.r.watchdog_recoveries, 2u);
  EXPECT_EQ(x.r.recovered_ticks[1], 404u);
  EXPECT_TRUE(x.r.watchdog_latched);
  EXPECT_TRUE(x.r.devices_neutral);
  EXPECT_EQ(x.r.neutral_tick, 504u);
  EXPECT_NE(x.r.neutral_reason.find("watchdog"), std::string::npos);
  // the tripping tick's command was already out; neutral from then on
  EXPECT_EQ(x.trace.neutrals[503] + 1, x.trace.neutrals[504]);
  EXPECT_EQ(x.trace.neutrals[999], 3) << "one neutral() per trip";
  for (std::uint64_t t = 505; t < 1000; ++t) ASSERT_EQ(x.trace.force[t], 0.0) << t;
  EXPECT_TRUE(x.trace.hold[999]);
  EXPECT_EQ(x.allocations, 0u);
}

TEST(WatchdogRunner, PolicyLatchNeverRecovers) {
  const Model m = scene_model("{misses: 5, policy: latch}");
  WatchdogRun x;
  run(m, stall(100, 5), x);
  EXPECT_EQ(x.r.watchdog_trips, 1u);
  EXPECT_EQ(x.r.watchdog_recoveries, 0u);
  EXPECT_TRUE(x.r.watchdog_latched);
  EXPECT_EQ(x.trace.neutrals[104], 1);
  for (std::uint64_t t = 105; t < 1000; ++t) ASSERT_TRUE(x.trace.hold[t]) << t;
  EXPECT_EQ(x.trace.force[999], 0.0);
}

TEST(WatchdogRunner, SceneKeysReachTheModel) {
  const Model m = scene_model("{misses: 7, policy: latch, stable_s: 2, ramp_s: 1.5, max_trips: 9}");
  EXPECT_EQ(m.loop.watchdog_misses, 7);
  EXPECT_EQ(m.loop.watchdog_policy, WatchdogPolicy::kLatch);
  EXPECT_EQ(m.loop.watchdog_stable_s, 2.0);
  EXPECT_EQ(m.loop.watchdog_ramp_s, 1.5);
  EXPECT_EQ(m.loop.watchdog_max_trips, 9);
  const Model d = scene_model("{}");
  EXPECT_EQ(d.loop.watchdog_misses, 10);
  EXPECT_EQ(d.loop.watchdog_policy, WatchdogPolicy::kRecover) << "recover by default";
  EXPECT_THROW(scene_model("{policy: sometimes}"), scene::SceneError);
  EXPECT_THROW(scene_model("{misses: 0}"), scene::SceneError);
}

}  // namespace
}  // namespace hapticd::loop

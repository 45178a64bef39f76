#include "engine/loop/runner.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "engine/core/error.h"
#include "engine/loop/clock.h"
#include "tests/support/fake_drivers.h"

namespace hapticd::loop {
namespace {

Model make_model(ClockKind clock, double rate_hz, double duration_s, int watchdog_misses = 10) {
  LoopParams p;
  p.rate_hz = rate_hz;
  p.duration_s = duration_s;
  p.clock = clock;
  p.watchdog_misses = watchdog_misses;
  return compile(p);
}

TEST(Compile, DerivesPeriodAndTicks) {
  const Model m = make_model(ClockKind::kOffline, 1000.0, 2.5);
  EXPECT_EQ(m.ticks, 2500u);
  EXPECT_EQ(m.period_ns, 1000000u);
  EXPECT_DOUBLE_EQ(m.dt_s, 1e-3);
  EXPECT_FALSE(m.columns.empty());
}

TEST(Compile, RejectsBadSettings) {
  LoopParams p;
  p.rate_hz = 0.0;
  EXPECT_THROW(compile(p), InputError);
  p.rate_hz = 1000.0;
  EXPECT_THROW(compile(p, {.clock = {}, .duration_s = -1.0, .seed = {}}), InputError);
  EXPECT_NO_THROW(compile(p, {.clock = {}, .duration_s = 0.0, .seed = {}})) << "0 = until stopped";
}

TEST(Pipeline, ListsTheStagesOfBothHalvesInOrder) {
  Pipeline p = default_pipeline();
  const char* sense[] = {"calibrate", "remove_device_field", "fuse", "joint_heading", "hand"};
  const char* act[] = {
      "object_poses", "fingertip_script", "proxies_and_force_law", "reactions_and_dynamics", "device_forces", "safety",
      "device"};
  for (int i = 0; i < kNumSenseStages; ++i) {
    EXPECT_EQ(p.sense[static_cast<std::size_t>(i)].name, sense[i]);
    EXPECT_NE(p.sense[static_cast<std::size_t>(i)].fn, nullptr);
    EXPECT_NE(p.sense[static_cast<std::size_t>(i)].guard, nullptr) << "every stage's output is checked finite";
  }
  for (int i = 0; i < kNumActStages; ++i) {
    EXPECT_EQ(p.act[static_cast<std::size_t>(i)].name, act[i]);
    EXPECT_NE(p.act[static_cast<std::size_t>(i)].fn, nullptr);
    EXPECT_NE(p.act[static_cast<std::size_t>(i)].guard, nullptr) << "every stage's output is checked finite";
  }
  EXPECT_EQ(find_stage(p, "safety"), &p.act[5]);
  EXPECT_EQ(find_stage(p, "contact"), nullptr);
}

// The safety stage turns the runner's inputs into this tick's fault bits, which the device stage obeys.
TEST(Safety, FaultBitsFollowTrackingDriverAndLatch) {
  const Model m = make_model(ClockKind::kOffline, 1000.0, 0.01);
  Data d = make_data(m);
  stage_safety(m, d);
  EXPECT_EQ(d.safety.faults, 0u);
  EXPECT_FALSE(d.safety.hold_neutral);
  d.tracking_lost = true;
  stage_safety(m, d);
  EXPECT_EQ(d.safety.faults, device::kFaultTrackingLost);
  EXPECT_TRUE(d.safety.hold_neutral);
  d.tracking_lost = false;
  d.safety.driver_fault = true;
  stage_safety(m, d);
  EXPECT_EQ(d.safety.faults, device::kFaultDriver);
  d.safety.driver_fault = false;
  d.safety.latched = true;  // a shutdown latch without its own bits
  stage_safety(m, d);
  EXPECT_EQ(d.safety.faults, device::kFaultShutdown);
  d.safety.latched_faults = device::kFaultDeadlineMiss;
  stage_safety(m, d);
  EXPECT_EQ(d.safety.faults, device::kFaultDeadlineMiss);
  EXPECT_TRUE(d.safety.hold_neutral);
}

TEST(Runner, OfflineRunsExactlyTheScenesTicks) {
  const Model m = make_model(ClockKind::kOffline, 1000.0, 3.0);
  Data d = make_data(m);
  test::FakeGloveDriver glove;
  Drivers drv{&glove, {}};
  Runner runner(m);
  const RunResult r = runner.run(d, default_pipeline(), drv, {}, {});
  EXPECT_EQ(r.ticks, 3000u);
  EXPECT_DOUBLE_EQ(r.sim_time_s, 3.0);
  EXPECT_EQ(d.tick, 2999u);
  EXPECT_DOUBLE_EQ(d.t_s, 2.999);
  EXPECT_EQ(d.glove_frames_total, 3000u);
  EXPECT_EQ(r.deadline_misses, 0u) << "offline has no deadlines";
  EXPECT_EQ(r.reason, StopReason::kCompleted);
  EXPECT_EQ(r.duration.count, 3000u);
}

TEST(Runner, RealtimeRunsExactlyTheScenesTicks) {
  const Model m = make_model(ClockKind::kRealtime, 1000.0, 0.2);
  Data d = make_data(m);
  Runner runner(m);
  const RunResult r = runner.run(d, default_pipeline(), {}, {}, {});
  EXPECT_EQ(r.ticks, 200u);
  EXPECT_DOUBLE_EQ(r.sim_time_s, 0.2);
  EXPECT_GE(r.wall_time_s, 0.199) << "real time cannot run ahead of the schedule";
}

// Loose: the machine is shared. The figure is printed for the record.
TEST(Runner, RealtimeHoldsTheRate) {
  const Model m = make_model(ClockKind::kRealtime, 1000.0, 2.5);
  Data d = make_data(m);
  Runner runner(m);
  const RunResult r = runner.run(d, default_pipeline(), {}, {}, {});
  const double achieved_hz = static_cast<double>(r.ticks - 1) / r.wall_time_s;
  std::printf(
      "real-time 1 kHz over %.2f s: achieved %.1f Hz; tick mean %.2f us p99 %.2f us max %.1f us; "
      "lateness p99 %.1f us max %.1f us; misses %llu; skipped periods %llu\n",
      r.wall_time_s, achieved_hz, r.duration.mean_us, r.duration.p99_us, r.duration.max_us, r.lateness.p99_us,
      r.lateness.max_us, static_cast<unsigned long long>(r.deadline_misses),
      static_cast<unsigned long long>(r.skipped_periods));
  EXPECT_EQ(r.ticks, 2500u);
  // The schedule holds: every period of the wall time was either ticked or skipped (no drift, no
  // bursts to catch up). On an idle machine achieved ≈ 1000 Hz; on a machine shared by parallel builds,
  // preemption skips periods, so the achieved rate is asserted loosely.
  const double scheduled_hz = static_cast<double>(r.ticks - 1 + r.skipped_periods) / r.wall_time_s;
  EXPECT_NEAR(scheduled_hz, 1000.0, 100.0);
  EXPECT_GT(achieved_hz, 500.0);
  EXPECT_LE(achieved_hz, 1001.0) << "never faster than the rate";
}

// ---- watchdog: an injected slow stage misses every deadline
double g_slow_stage_us = 0.0;
void slow_stage(const Model&, Data&) {
  const std::uint64_t until = monotonic_ns() + static_cast<std::uint64_t>(g_slow_stage_us * 1e3);
  while (monotonic_ns() < until) {
  }
}
void command_stage(const Model&, Data& d) { d.servo_valid = true; }

TEST(Runner, WatchdogPutsDevicesToNeutralAfterConsecutiveMisses) {
  LoopParams lp;
  lp.rate_hz = 1000.0;
  lp.duration_s = 0.05;
  lp.clock = ClockKind::kRealtime;
  lp.watchdog_misses = 5;
  lp.watchdog_policy = WatchdogPolicy::kLatch;  // the recover policy: tests/loop/watchdog_test.cpp
  const Model m = compile(lp);
  Data d = make_data(m);
  Pipeline p = default_pipeline();
  find_stage(p, "proxies_and_force_law")->fn = &slow_stage;  // takes 1.5 periods
  find_stage(p, "device")->fn = &command_stage;              // a command every tick
  g_slow_stage_us = 1500.0;
  test::FakeDeviceDriver dev;
  Drivers drv{nullptr, {&dev}};
  Runner runner(m);
  const RunResult r = runner.run(d, p, drv, {}, {});
  EXPECT_EQ(r.ticks, 50u);
  EXPECT_EQ(r.deadline_misses, 50u);
  EXPECT_TRUE(r.watchdog_tripped);
  EXPECT_EQ(r.watchdog_tick, 4u) << "5th consecutive miss";
  EXPECT_TRUE(r.devices_neutral);
  EXPECT_NE(r.neutral_reason.find("watchdog"), std::string::npos) << r.neutral_reason;
  EXPECT_EQ(dev.neutrals, 1);
  EXPECT_EQ(dev.writes, 5) << "ticks 0..4 wrote; nothing after the trip";
  EXPECT_GT(r.skipped_periods, 0u) << "overruns skip periods instead of bursting";
}

TEST(Runner, WatchdogIgnoresOfflineRuns) {
  const Model m = make_model(ClockKind::kOffline, 1000.0, 0.02, 2);
  Data d = make_data(m);
  Pipeline p = default_pipeline();
  find_stage(p, "proxies_and_force_law")->fn = &slow_stage;
  g_slow_stage_us = 1500.0;
  Runner runner(m);
  const RunResult r = runner.run(d, p, {}, {}, {});
  EXPECT_EQ(r.deadline_misses, 0u);
  EXPECT_FALSE(r.watchdog_tripped);
}

TEST(Runner, TrackingLossHoldsDevicesAtNeutralUntilItReturns) {
  const Model m = make_model(ClockKind::kOffline, 1000.0, 0.01);
  Data d = make_data(m);
  Pipeline p = default_pipeline();
  find_stage(p, "device")->fn = &command_stage;
  test::FakeGloveDriver glove;
  glove.tracking_lost = true;
  test::FakeDeviceDriver dev;
  Drivers drv{&glove, {&dev}};
  Runner runner(m);
  RunResult r = runner.run(d, p, drv, {}, {});
  EXPECT_EQ(dev.writes, 0);
  EXPECT_EQ(r.tracking_lost_ticks, 10u);
  glove.tracking_lost = false;
  d.safety.at_neutral = false;
  r = runner.run(d, p, drv, {}, {});
  EXPECT_EQ(dev.writes, 10);
  EXPECT_FALSE(r.devices_neutral) << "tracking loss does not latch";
}

TEST(Runner, DisconnectedDeviceDriverHoldsDevicesAtNeutral) {
  const Model m = make_model(ClockKind::kOffline, 1000.0, 0.01);
  Data d = make_data(m);
  Pipeline p = default_pipeline();
  find_stage(p, "device")->fn = &command_stage;
  test::FakeGloveDriver glove;
  test::FakeDeviceDriver dev;
  Drivers drv{&glove, {&dev}};
  Runner runner(m);
  RunResult r = runner.run(d, p, drv, {}, {});
  EXPECT_EQ(dev.writes, 10);
  dev.connected = false;  // e.g. the serial board was unplugged
  r = runner.run(d, p, drv, {}, {});
  EXPECT_EQ(dev.writes, 10);   // nothing written while faulted ...
  EXPECT_EQ(dev.neutrals, 1);  // ... but neutral, once, in the first faulted tick
  EXPECT_EQ(r.device_fault_ticks, 10u);
  dev.connected = true;  // replugged: commands flow again, nothing latched
  r = runner.run(d, p, drv, {}, {});
  EXPECT_EQ(dev.writes, 20);
  EXPECT_FALSE(r.devices_neutral);
}

// ---- stop flag (what SIGINT/SIGTERM set)
volatile std::sig_atomic_t g_test_stop = 0;
void stop_at_tick_10(const Model&, Data& d) {
  if (d.tick == 10) g_test_stop = SIGTERM;
}

TEST(Runner, StopFlagEndsTheRunAfterTheCurrentTickWithDevicesNeutral) {
  const Model m = make_model(ClockKind::kOffline, 1000.0, 10.0);
  Data d = make_data(m);
  Pipeline p = default_pipeline();
  find_stage(p, "calibrate")->fn = &stop_at_tick_10;
  test::FakeDeviceDriver dev;
  Drivers drv{nullptr, {&dev}};
  RunOptions o;
  o.stop = &g_test_stop;
  Runner runner(m);
  const RunResult r = runner.run(d, p, drv, {}, o);
  EXPECT_EQ(r.ticks, 11u);
  EXPECT_EQ(r.reason, StopReason::kSignal);
  EXPECT_EQ(r.signal, SIGTERM);
  EXPECT_TRUE(r.devices_neutral);
  EXPECT_EQ(dev.neutrals, 1);
}

// ---- commands enter at the start of a tick, at most kMaxCommandsPerTick at a time
int g_commands_seen[4] = {};
void count_commands(const Model&, Data& d) {
  if (d.tick < 4) g_commands_seen[d.tick] = d.command_count;
}

TEST(Runner, CommandsEnterAtTheStartOfATick) {
  const Model m = make_model(ClockKind::kOffline, 1000.0, 0.004);
  Data d = make_data(m);
  Pipeline p = default_pipeline();
  find_stage(p, "calibrate")->fn = &count_commands;
  CommandQueue q(128);
  for (int i = 0; i < kMaxCommandsPerTick + 5; ++i)
    ASSERT_TRUE(q.try_push(Command{CommandType::kWristPose, 0, 0.0, {}, {1, 0, 0, 0}}));
  RunOptions o;
  o.commands = &q;
  Runner runner(m);
  runner.run(d, p, {}, {}, o);
  EXPECT_EQ(g_commands_seen[0], kMaxCommandsPerTick);
  EXPECT_EQ(g_commands_seen[1], 5);
  EXPECT_EQ(g_commands_seen[2], 0);
  EXPECT_EQ(d.commands_total, static_cast<std::uint64_t>(kMaxCommandsPerTick + 5));
}

}  // namespace
}  // namespace hapticd::loop

#include "engine/hand/calibration.h"
#include "engine/scene/scene.h"

namespace hapticd::loop {
namespace {

TEST(Compile, FromASceneWithCommandLineOverrides) {
  const std::string yaml =
      "format: hapticd-scene/1\n"
      "glove: {driver: none}\n"
      "script: {index: {motion: press, start: [0, 0, 0.8]}}\n"
      "loop: {rate_hz: 500, clock: offline, duration_s: 4, seed: 9}\n";
  const scene::SceneSpec spec = scene::parse_scene(yaml, "inline.yaml", ".");
  const Model m = compile(spec);
  EXPECT_EQ(m.loop.rate_hz, 500.0);
  EXPECT_EQ(m.loop.clock, ClockKind::kOffline);
  EXPECT_EQ(m.ticks, 2000u);
  EXPECT_EQ(m.period_ns, 2000000u);
  EXPECT_EQ(m.loop.seed, 9u);
  const Model o = compile(spec, {.clock = ClockKind::kRealtime, .duration_s = 1.0, .seed = 42});
  EXPECT_EQ(o.loop.clock, ClockKind::kRealtime);
  EXPECT_EQ(o.ticks, 500u);
  EXPECT_EQ(o.loop.seed, 42u);
}

TEST(Compile, TheHandCalibrationFileSetsTheGyroscopeBiasAndScale) {
  hand::HandCalibration cal = hand::calibration_from_model(hand::make_hand_model({}));
  cal.gyro_bias_rad_s[4] = Vec3(0.01, -0.02, 0.03);
  cal.gyro_T[4](0, 0) = 1.02;
  const std::string dir = ::testing::TempDir();
  hand::write_calibration_json(dir + "/hand_cal_for_compile.json", cal);
  const std::string yaml =
      "format: hapticd-scene/1\nhand: {calibration: hand_cal_for_compile.json}\nloop: {clock: offline, duration_s: "
      "1}\n";
  const Model m = compile(scene::parse_scene(yaml, "inline.yaml", dir));
  EXPECT_EQ(m.fusion.sensors[4].calibration.gyr_bias_rad_s, cal.gyro_bias_rad_s[4]);
  EXPECT_DOUBLE_EQ(m.fusion.sensors[4].calibration.gyr_T(0, 0), 1.02);
  EXPECT_TRUE(m.fusion.sensors[3].calibration.gyr_T.isIdentity());
}

TEST(Compile, JointHeadingCorrectionOnByDefaultWithDevicesOnly) {
  auto tau = [](const std::string& hand) {
    const std::string yaml = "format: hapticd-scene/1\nhand: " + hand + "\nloop: {clock: offline, duration_s: 1}\n";
    return compile(scene::parse_scene(yaml, "inline.yaml", ".")).joint_heading_tau_s;
  };
  EXPECT_EQ(tau("{sensor_layout: paper-12}"), 0.0);
  EXPECT_EQ(tau("{sensor_layout: devices-11}"), 1.0);
  EXPECT_EQ(tau("{sensor_layout: devices-11, joint_heading_tau_s: 0}"), 0.0);
  EXPECT_EQ(tau("{sensor_layout: paper-12, joint_heading_tau_s: 2.5}"), 2.5);
}

}  // namespace
}  // namespace hapticd::loop

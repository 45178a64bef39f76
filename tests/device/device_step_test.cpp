// The device stage: limits, slew, 50 Hz decimation, neutral on faults and bad input, no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "engine/core/error.h"
#include "engine/device/device.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::device {
namespace {

DeviceModel two_devices(double loop_hz = 1000.0) {
  std::vector<DeviceParams> ps(2);
  ps[0].finger = Finger::kIndex;
  ps[1].finger = Finger::kThumb;
  ps[1].name = "thumb";
  return make_device_model(ps, loop_hz);
}

void run(const DeviceModel& m, DeviceData& d, int ticks) {
  for (int i = 0; i < ticks; ++i) device_step(m, d);
}

TEST(DeviceStep, StartsAtNeutral) {
  const DeviceModel m = two_devices();
  DeviceData d = make_device_data(m);
  EXPECT_TRUE(d.servo.neutral);
  EXPECT_EQ(d.servo.device_count, 2);
  for (int k = 0; k < 2; ++k)
    for (int s = 0; s < 3; ++s) EXPECT_EQ(d.servo.pulse_us[static_cast<size_t>(k)][static_cast<size_t>(s)], 1500);
  run(m, d, 100);  // zero force: stays at the rest pulses
  EXPECT_FALSE(d.servo.neutral);
  for (int s = 0; s < 3; ++s) EXPECT_EQ(d.servo.pulse_us[0][static_cast<size_t>(s)], 1500);
}

TEST(DeviceStep, DecimatesTo50Hz) {
  const DeviceModel m = two_devices();
  ASSERT_EQ(m.ticks_per_frame, 20);
  DeviceData d = make_device_data(m);
  int frames = 0;
  uint32_t last_frame = d.servo.frame;
  for (int t = 0; t < 1000; ++t) {
    d.f_F_N[0] = Vec3(0.1 * std::sin(t * 0.05), 0.0, -0.5 - 0.4 * std::sin(t * 0.031));  // changes every tick
    const auto before = d.servo.pulse_us;
    device_step(m, d);
    if (d.new_frame) {
      ++frames;
      EXPECT_EQ(t % 20, 0) << t;
      EXPECT_EQ(d.servo.frame, last_frame + 1);
      last_frame = d.servo.frame;
    } else {
      EXPECT_EQ(d.servo.pulse_us, before) << t;  // pulses only change at frames
    }
  }
  EXPECT_EQ(frames, 50);  // 1 s at 1 kHz → 50 servo frames
  EXPECT_EQ(d.frames, 50u);
}

TEST(DeviceStep, SlewLimitsEveryFrame) {
  std::vector<DeviceParams> ps(1);
  ps[0].render.force_cutoff_hz = 0.0;  // a true step reaches the slew limiter
  ps[0].render.slew_deg_s = 200.0;     // 200°/s · 10 µs/° / 50 Hz = 40 µs per frame
  const DeviceModel m = make_device_model(ps, 1000.0);
  EXPECT_NEAR(m.coeffs[0].slew_us_per_frame[0], 40.0, 1e-12);
  DeviceData d = make_device_data(m);
  d.f_F_N[0] = Vec3(0, 0, -1.5);
  std::array<uint16_t, 3> prev = {1500, 1500, 1500};
  bool limited = false;
  for (int t = 0; t < 2000; ++t) {
    device_step(m, d);
    if (!d.new_frame) continue;
    for (size_t s = 0; s < 3; ++s) EXPECT_LE(std::abs(d.servo.pulse_us[0][s] - prev[s]), 40) << t;
    limited = limited || (d.flags[0] & kFlagSlewLimited);
    prev = d.servo.pulse_us[0];
  }
  EXPECT_TRUE(limited);
  for (size_t s = 0; s < 3; ++s) EXPECT_NEAR(d.pulse_cmd_us[0][s], d.pulse_target_us[0][s], 1e-9);  // arrives
  EXPECT_GT(d.servo.pulse_us[0][0], 1600);  // 1.5 N winds the wires in (direction +1)
}

TEST(DeviceStep, PulsesStayInTheCalibratedRange) {
  std::vector<DeviceParams> ps(1);
  for (auto& c : ps[0].calibration) {
    c.min_us = 1450.0;
    c.max_us = 1620.0;
  }
  ps[0].calibration[1].direction = -1;
  ps[0].render.slew_deg_s = 0.0;
  const DeviceModel m = make_device_model(ps, 1000.0);
  DeviceData d = make_device_data(m);
  bool clamped = false;
  for (int t = 0; t < 4000; ++t) {
    const double a = t * 0.01;
    d.f_F_N[0] = 3.0 * Vec3(std::cos(a), std::sin(a), -0.5);  // beyond f_max, steep tilts
    device_step(m, d);
    clamped = clamped || (d.flags[0] & kFlagPulseClamped);
    for (size_t s = 0; s < 3; ++s) {
      EXPECT_GE(d.servo.pulse_us[0][s], 1450);
      EXPECT_LE(d.servo.pulse_us[0][s], 1620);
    }
    EXPECT_LE(d.f_normal_N[0], 1.5 + 1e-12);
    EXPECT_TRUE(d.flags[0] & kFlagForceClamped);
  }
  EXPECT_TRUE(clamped);
}

TEST(DeviceStep, ServoTravelIsLimited) {
  std::vector<DeviceParams> ps(1);
  ps[0].servo.range_deg = 10.0;
  ps[0].render.force_cutoff_hz = 0.0;
  const DeviceModel m = make_device_model(ps, 1000.0);
  DeviceData d = make_device_data(m);
  d.f_F_N[0] = Vec3(0, 0, -1.5);  // 1.8 mm on a 5 mm spool = 20.5°
  device_step(m, d);
  EXPECT_TRUE(d.flags[0] & kFlagAngleClamped);
  for (double a : d.servo_angle_rad[0]) EXPECT_NEAR(a, deg_to_rad(10.0), 1e-12);
}

TEST(DeviceStep, NeutralInTheSameTickOnEveryFault) {
  const DeviceModel m = two_devices();
  for (uint32_t fault : {kFaultTrackingLost, kFaultDeadlineMiss, kFaultDriver, kFaultShutdown}) {
    DeviceData d = make_device_data(m);
    d.f_F_N[0] = Vec3(0.2, 0.1, -1.0);
    d.f_F_N[1] = Vec3(0, 0, -0.7);
    run(m, d, 205);  // mid-frame, well away from neutral
    ASSERT_NE(d.servo.pulse_us[0][0], 1500);
    const uint32_t frame = d.servo.frame;
    d.faults = fault;
    device_step(m, d);
    EXPECT_TRUE(d.new_frame);
    EXPECT_EQ(d.servo.frame, frame + 1);
    EXPECT_TRUE(d.servo.neutral);
    EXPECT_EQ(d.neutral_reason, fault);
    EXPECT_STRNE(fault_name(d.neutral_reason), "none");
    for (size_t k = 0; k < 2; ++k) {
      EXPECT_TRUE(d.flags[k] & kFlagNeutral);
      for (size_t s = 0; s < 3; ++s) EXPECT_EQ(d.servo.pulse_us[k][s], 1500);
    }
    // while the fault lasts: neutral, re-sent at the frame rate only
    int frames = 0;
    for (int t = 0; t < 100; ++t) {
      device_step(m, d);
      frames += d.new_frame;
      EXPECT_TRUE(d.servo.neutral);
    }
    EXPECT_EQ(frames, 5);
    // fault cleared: back to rendering, slew-limited from neutral, at the next frame
    d.faults = 0;
    run(m, d, 200);
    EXPECT_FALSE(d.servo.neutral);
    EXPECT_NE(d.servo.pulse_us[0][0], 1500);
  }
}

TEST(DeviceStep, NonFiniteForceGoesNeutralAndFlags) {
  const DeviceModel m = two_devices();
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    DeviceData d = make_device_data(m);
    d.f_F_N[0] = Vec3(0, 0, -1.0);
    d.f_F_N[1] = Vec3(0, 0, -1.0);
    run(m, d, 300);
    d.f_F_N[1] = Vec3(0, bad, -1.0);
    device_step(m, d);
    EXPECT_TRUE(d.servo.neutral);
    EXPECT_TRUE(d.neutral_reason & kFaultBadInput);
    EXPECT_TRUE(d.flags[1] & kFlagBadInput);
    EXPECT_FALSE(d.flags[0] & kFlagBadInput);
    for (size_t k = 0; k < 2; ++k)
      for (size_t s = 0; s < 3; ++s) EXPECT_EQ(d.servo.pulse_us[k][s], 1500);
    EXPECT_EQ(d.bad_input_ticks, 1u);
    // the filter state was reset: nothing non-finite lingers after the input recovers
    d.f_F_N[1] = Vec3(0, 0, -1.0);
    run(m, d, 300);
    EXPECT_TRUE(d.f_filtered_N[1].allFinite());
    EXPECT_FALSE(d.servo.neutral);
  }
}

TEST(DeviceStep, LowPassSettlesOnTheForce) {
  const DeviceModel m = two_devices();
  DeviceData d = make_device_data(m);
  d.f_F_N[0] = Vec3(0, 0, -1.0);
  device_step(m, d);
  EXPECT_LT(d.f_normal_N[0], 0.2);  // 20 Hz cutoff: one 1 ms tick moves ~12 %
  run(m, d, 500);
  EXPECT_NEAR(d.f_normal_N[0], 1.0, 1e-6);
}

TEST(DeviceStep, NoHeapAllocationPerStep) {
  const DeviceModel m = two_devices();
  DeviceData d = make_device_data(m);
  test::AllocCounter counter;
  for (int t = 0; t < 20000; ++t) {
    d.f_F_N[0] = Vec3(0.3 * std::sin(t * 1e-3), 0.2, -1.0 - 0.5 * std::cos(t * 2e-3));
    d.f_F_N[1] = (t % 5000 == 17) ? Vec3(std::nan(""), 0, 0) : Vec3(0, 0, -0.4);
    d.faults = (t % 7000 == 3) ? kFaultDeadlineMiss : 0u;
    device_step(m, d);
  }
  EXPECT_EQ(counter.allocations(), 0u);
}

TEST(DeviceModelSetup, RejectsBadParameters) {
  auto expect_error = [](DeviceParams p, const char* key) {
    std::vector<DeviceParams> ps{p};
    try {
      (void)make_device_model(ps, 1000.0);
      ADD_FAILURE() << "no error for " << key;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  DeviceParams p;
  p.geometry.r_static_m = -1;
  expect_error(p, "devices[0].geometry.r_static");
  p = {};
  p.calibration[2].neutral_us = 2500;
  expect_error(p, "devices[0].calibration.servos[2].neutral_us");
  p = {};
  p.render.tilt_max_rad = deg_to_rad(95);
  expect_error(p, "devices[0].render.tilt_max");
  p = {};
  p.geometry.actuation = Actuation::kHorn;
  p.servo.range_deg = 100;
  expect_error(p, "devices[0].geometry.horn_rest");
  p = {};
  p.skin.law = SkinLaw::kTable;
  expect_error(p, "devices[0].skin.table");
  std::vector<DeviceParams> same(2);
  EXPECT_THROW((void)make_device_model(same, 1000.0), InputError);  // two devices on one finger
}

}  // namespace
}  // namespace hapticd::device

// The simulated device: rate-limited, lagging servos; recorded frames; motor report.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "drivers/device/factory.h"
#include "drivers/device/sim/sim_device.h"
#include "engine/core/error.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::device {
namespace {

DeviceModel one_device() {
  std::vector<DeviceParams> ps(1);
  return make_device_model(ps, 1000.0);
}

TEST(SimDevice, FollowsWithRateLimitAndLag) {
  const DeviceModel m = one_device();
  SimDevice sim(m);
  sim.start();
  ServoCommand c;
  c.device_count = 1;
  c.pulse_us[0] = {2100, 1500, 900};
  c.frame = 1;
  double prev = sim.position_us()[0][0];
  const double max_step = 600.0 * 10.0 * 1e-3;  // 600°/s · 10 µs/° · 1 ms
  bool hit_rate_limit = false;
  for (int t = 0; t < 1000; ++t) {
    sim.write(c);
    const double now = sim.position_us()[0][0];
    EXPECT_LE(now - prev, max_step + 1e-9);
    hit_rate_limit = hit_rate_limit || std::abs(now - prev - max_step) < 1e-9;
    prev = now;
  }
  EXPECT_TRUE(hit_rate_limit);
  EXPECT_NEAR(sim.position_us()[0][0], 2100.0, 1.0);
  EXPECT_NEAR(sim.position_us()[0][1], 1500.0, 1e-9);
  EXPECT_NEAR(sim.position_us()[0][2], 900.0, 1.0);
  ASSERT_EQ(sim.recorded().size(), 1u);  // one distinct frame, written 1000 times
  EXPECT_EQ(sim.recorded()[0].cmd.pulse_us[0][0], 2100);
}

TEST(SimDevice, NeutralAndMotors) {
  const DeviceModel m = one_device();
  SimDevice sim(m);
  sim.start();
  ServoCommand c;
  c.device_count = 1;
  c.pulse_us[0] = {1700, 1700, 1700};
  c.frame = 1;
  for (int t = 0; t < 50; ++t) sim.write(c);
  DeviceMotors motors = sim.motors();
  EXPECT_EQ(motors.device_count, 1);
  EXPECT_EQ(motors.finger[0], static_cast<uint8_t>(Finger::kIndex));
  EXPECT_GT(motors.motors[0][0].activity, 0.0);  // still moving
  EXPECT_LE(motors.motors[0][0].activity, 1.0);
  // motors sit dorsal of the nail (z_G > 0), around the device axis
  for (const MotorState& s : motors.motors[0]) {
    EXPECT_GT(s.p_S_m[2], 0.007);
    EXPECT_NEAR(std::hypot(s.p_S_m[0] - 0.012, s.p_S_m[1]), 0.008, 1e-12);
  }
  sim.stop();  // neutral
  EXPECT_TRUE(sim.health().at_neutral);
  for (int t = 0; t < 1000; ++t) sim.write(c);  // same frame: ignored, servos settle at neutral
  EXPECT_NEAR(sim.position_us()[0][0], 1500.0, 1.0);
  motors = sim.motors();
  EXPECT_LT(motors.motors[0][0].activity, 0.01);
}

TEST(SimDevice, RecordsIntoAPreallocatedBuffer) {
  const DeviceModel m = one_device();
  SimDeviceParams sp;
  sp.record_capacity = 100;
  SimDevice sim(m, sp);
  sim.start();
  DeviceData d = make_device_data(m);
  test::AllocCounter counter;
  for (int t = 0; t < 5000; ++t) {
    d.f_F_N[0] = Vec3(0, 0, -0.5 - 0.5 * std::sin(t * 1e-2));
    device_step(m, d);
    sim.write(d.servo);
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_EQ(sim.recorded().size(), 100u);
  EXPECT_EQ(sim.records_dropped(), 150u);  // 250 frames at 50 Hz in 5 s
  EXPECT_NEAR(sim.recorded()[1].t_s - sim.recorded()[0].t_s, 0.02, 1e-9);
}

TEST(DeviceFactory, ByName) {
  const DeviceModel m = one_device();
  EXPECT_EQ(make_device_driver("sim", m, 1e-3)->describe(), "sim");
  EXPECT_EQ(make_device_driver("serial:/dev/ttyACM3@57600", m, 1e-3)->describe(), "serial:/dev/ttyACM3@57600");
  EXPECT_THROW(make_device_driver("usb:3", m, 1e-3), InputError);
  EXPECT_THROW(make_device_driver("serial:/dev/ttyACM3@7", m, 1e-3), InputError);
  const ServoCommand n = neutral_command(m);
  EXPECT_TRUE(n.neutral);
  EXPECT_EQ(n.device_count, 1);
  EXPECT_EQ(n.pulse_us[0][1], 1500);
}

}  // namespace
}  // namespace hapticd::device

// The fingertip-device driver contract (engine/core/device_driver.h, drivers/device/README.md), one
// typed suite run against every device driver: the simulated devices and the serial servo board
// through a pseudo-terminal (the fake board decodes what the host sends). A harness per driver says
// what reached the device.
#include <gtest/gtest.h>

#include <stdlib.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "drivers/device/serial/serial_device.h"
#include "drivers/device/sim/sim_device.h"
#include "engine/device/device.h"
#include "tests/drivers/device/fake_board.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::device {
namespace {

template <typename F>
bool eventually(F cond, double seconds = 5.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return cond();
}

DeviceModel two_devices() {
  std::vector<DeviceParams> ps(2);
  ps[1].finger = Finger::kMiddle;
  return make_device_model(ps, 1000.0);
}

// ---- harnesses: driver() is not started; servo_frames(n) waits until the device saw n distinct
// servo frames since the start and returns them; saw_neutral() waits until it was sent to neutral.

struct SimHarness {
  static constexpr const char* kKind = "sim";
  static constexpr bool kCanVanish = false;  // nothing to unplug
  DeviceModel model = two_devices();
  SimDevice dev{model};
  DeviceDriver& driver() { return dev; }
  std::vector<ServoCommand> servo_frames(size_t) {
    std::vector<ServoCommand> v;
    for (const RecordedCommand& r : dev.recorded()) v.push_back(r.cmd);
    return v;
  }
  bool saw_neutral() {  // the servos head for the calibrated neutral
    for (int t = 0; t < 2000; ++t) dev.write(dev.recorded().empty() ? ServoCommand{} : dev.recorded().back().cmd);
    const ServoCommand n = neutral_command(model);
    for (size_t k = 0; k < 2; ++k)
      for (size_t s = 0; s < 3; ++s)
        if (std::abs(dev.position_us()[k][s] - n.pulse_us[k][s]) > 1.0) return false;
    return true;
  }
  void vanish() {}
};

struct SerialHarness {
  static constexpr const char* kKind = "serial:";
  static constexpr bool kCanVanish = true;  // the board is unplugged
  DeviceModel model = two_devices();
  std::string dir;
  std::unique_ptr<test::FakeBoard> board;
  std::unique_ptr<SerialDevice> dev;
  std::vector<ServoCommand> servos;
  bool neutral_seen = false;
  SerialHarness() {
    char tmpl[] = "/tmp/hapticd-device-conformance-XXXXXX";
    dir = mkdtemp(tmpl);
    board = std::make_unique<test::FakeBoard>(dir + "/ttyBOARD");
    SerialDeviceParams p;
    p.path = dir + "/ttyBOARD";
    dev = std::make_unique<SerialDevice>(p, neutral_command(model));
  }
  ~SerialHarness() {
    dev.reset();
    board.reset();
    std::filesystem::remove_all(dir);
  }
  DeviceDriver& driver() { return *dev; }
  // reads the board's frames for up to `ms`, or until done()
  template <typename F>
  void pump(F done, int ms = 5000) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    wire::Frame f;
    while (!done() && std::chrono::steady_clock::now() < end) {
      if (!board->next(f, std::chrono::milliseconds(20))) continue;
      ServoCommand c;
      if (f.type == wire::kServo && wire::decode_pulses(f, c)) servos.push_back(c);
      if (f.type == wire::kNeutral) neutral_seen = true;
    }
  }
  std::vector<ServoCommand> servo_frames(size_t n) {
    pump([&] { return servos.size() >= n; });
    pump([] { return false; }, 100);  // and nothing more arrives
    return servos;
  }
  bool saw_neutral() {
    neutral_seen = false;
    pump([&] { return neutral_seen; });
    return neutral_seen;
  }
  void vanish() { board->close_pty(); }
};

ServoCommand servo_cmd(uint32_t frame) {
  ServoCommand c;
  c.device_count = 2;
  c.frame = frame;
  for (size_t k = 0; k < 2; ++k)
    for (size_t s = 0; s < 3; ++s) c.pulse_us[k][s] = static_cast<uint16_t>(1400 + 10 * frame + 3 * s + 50 * k);
  return c;
}

template <class H>
class DeviceConformance : public ::testing::Test {
 protected:
  H harness;
  DeviceDriver& d() { return harness.driver(); }
};

using Devices = ::testing::Types<SimHarness, SerialHarness>;
TYPED_TEST_SUITE(DeviceConformance, Devices);

TYPED_TEST(DeviceConformance, DescribeNamesTheKind) {
  EXPECT_EQ(this->d().describe().rfind(TypeParam::kKind, 0), 0u) << this->d().describe();
}

TYPED_TEST(DeviceConformance, ConnectedBetweenStartAndStop) {
  EXPECT_FALSE(this->d().health().connected);
  this->d().start();
  EXPECT_TRUE(eventually([&] { return this->d().health().connected; }));
  EXPECT_TRUE(this->d().health().at_neutral) << "a device starts at neutral";
  this->d().stop();
  EXPECT_FALSE(this->d().health().connected);
  EXPECT_TRUE(this->d().health().at_neutral) << "stop() sends neutral first";
  this->d().stop();  // twice is harmless
}

// write() is called every tick; only a new frame (ServoCommand::frame) goes to the device, once.
TYPED_TEST(DeviceConformance, EachNewFrameReachesTheDeviceOnce) {
  this->d().start();
  ASSERT_TRUE(eventually([&] { return this->d().health().connected; }));
  for (uint32_t frame = 1; frame <= 3; ++frame)
    for (int tick = 0; tick < 20; ++tick) {
      this->d().write(servo_cmd(frame));
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  const std::vector<ServoCommand> seen = this->harness.servo_frames(3);
  ASSERT_EQ(seen.size(), 3u);
  for (uint32_t i = 0; i < 3; ++i) {
    EXPECT_EQ(seen[i].device_count, 2);
    EXPECT_EQ(seen[i].pulse_us, servo_cmd(i + 1).pulse_us) << i;
  }
  EXPECT_FALSE(this->d().health().at_neutral);
  EXPECT_GE(this->d().health().commands_sent, 3u);
  this->d().stop();
}

TYPED_TEST(DeviceConformance, NeutralGoesToTheCalibratedNeutral) {
  this->d().start();
  ASSERT_TRUE(eventually([&] { return this->d().health().connected; }));
  this->d().write(servo_cmd(1));
  (void)this->harness.servo_frames(1);
  this->d().neutral();
  EXPECT_TRUE(this->d().health().at_neutral);
  EXPECT_TRUE(this->harness.saw_neutral());
  this->d().stop();
}

TYPED_TEST(DeviceConformance, WriteNeutralAndHealthAllocateNothing) {
  this->d().start();
  ASSERT_TRUE(eventually([&] { return this->d().health().connected; }));
  {
    hapticd::test::AllocCounter counter;
    for (uint32_t t = 0; t < 200; ++t) {
      this->d().write(servo_cmd(t / 20));
      if (t % 50 == 49) this->d().neutral();
      (void)this->d().health();
    }
    EXPECT_EQ(counter.allocations(), 0u);
  }
  this->d().stop();
}

// A device that vanishes (unplugged board) reports it: the loop then holds every device at neutral.
TYPED_TEST(DeviceConformance, AVanishedDeviceIsNotConnected) {
  if (!TypeParam::kCanVanish) GTEST_SKIP() << "a simulated device cannot vanish";
  this->d().start();
  ASSERT_TRUE(eventually([&] { return this->d().health().connected; }));
  this->harness.vanish();
  for (uint32_t t = 0; t < 50; ++t) this->d().write(servo_cmd(t));
  EXPECT_TRUE(eventually([&] { return !this->d().health().connected; }));
  this->d().stop();
}

}  // namespace
}  // namespace hapticd::device

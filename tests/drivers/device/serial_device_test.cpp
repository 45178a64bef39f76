// The serial servo-board driver over a pseudo-terminal: the test plays the board on the pty master.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "drivers/device/serial/serial_device.h"
#include "engine/core/error.h"
#include "tests/drivers/device/fake_board.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::device {
namespace {

using test::Clock;
using test::FakeBoard;
using test::kPatience;

ServoCommand neutral_cmd() {
  ServoCommand c;
  c.device_count = 2;
  c.pulse_us[0] = {1500, 1490, 1510};
  c.pulse_us[1] = {1505, 1495, 1500};
  c.neutral = true;
  return c;
}

ServoCommand servo_cmd(uint32_t frame) {
  ServoCommand c = neutral_cmd();
  c.neutral = false;
  c.frame = frame;
  for (size_t k = 0; k < c.device_count; ++k)
    for (auto& u : c.pulse_us[k]) u = static_cast<uint16_t>(u + 3 * frame);
  return c;
}

template <typename F>
bool eventually(F cond) {
  const auto end = Clock::now() + kPatience;
  while (Clock::now() < end) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return cond();
}

class SerialDeviceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/hapticd-serial-device-XXXXXX";
    dir_ = mkdtemp(tmpl);
    link_ = dir_ + "/ttyBOARD";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  SerialDeviceParams params() const {
    SerialDeviceParams p;
    p.path = link_;
    p.baud = 115200;
    return p;
  }
  std::string dir_, link_;
};

void expect_greeting(FakeBoard& board) {
  wire::Frame f;
  ASSERT_TRUE(board.next_non_heartbeat(f));
  EXPECT_EQ(f.type, wire::kHello);
  ASSERT_TRUE(board.next_non_heartbeat(f));
  ASSERT_EQ(f.type, wire::kNeutral);
  ServoCommand c;
  ASSERT_TRUE(wire::decode_pulses(f, c));
  EXPECT_EQ(c.device_count, 2);
  EXPECT_EQ(c.pulse_us, neutral_cmd().pulse_us);
}

TEST_F(SerialDeviceTest, FramesReachTheBoardAndNeutralOnStop) {
  FakeBoard board(link_);
  SerialDevice dev(params(), neutral_cmd());
  dev.start();
  expect_greeting(board);
  for (uint32_t i = 1; i <= 10; ++i) {
    dev.write(servo_cmd(i));
    dev.write(servo_cmd(i));  // same frame again: not resent
    wire::Frame f;
    ASSERT_TRUE(board.next_non_heartbeat(f)) << i;
    ASSERT_EQ(f.type, wire::kServo);
    ServoCommand c;
    ASSERT_TRUE(wire::decode_pulses(f, c));
    EXPECT_EQ(c.pulse_us, servo_cmd(i).pulse_us);
  }
  EXPECT_TRUE(eventually([&] { return dev.health().acks >= 12; }));
  EXPECT_FALSE(dev.health().at_neutral);
  // idle link: heartbeats keep the board's watchdog fed
  wire::Frame hb;
  ASSERT_TRUE(board.next(hb));
  EXPECT_EQ(hb.type, wire::kHeartbeat);
  // the loop's neutral() goes out at once
  dev.neutral();
  wire::Frame f;
  ASSERT_TRUE(board.next_non_heartbeat(f));
  EXPECT_EQ(f.type, wire::kNeutral);
  dev.write(servo_cmd(11));
  ASSERT_TRUE(board.next_non_heartbeat(f));
  EXPECT_EQ(f.type, wire::kServo);
  dev.stop();
  ASSERT_TRUE(board.next_non_heartbeat(f));
  EXPECT_EQ(f.type, wire::kNeutral);  // stop() sends neutral last
  EXPECT_FALSE(dev.health().connected);
  EXPECT_EQ(dev.health().write_errors, 0u);
}

TEST_F(SerialDeviceTest, SurvivesUnplugAndReplug) {
  FakeBoard board(link_);
  SerialDevice dev(params(), neutral_cmd());
  dev.start();
  expect_greeting(board);
  dev.write(servo_cmd(1));
  wire::Frame f;
  ASSERT_TRUE(board.next_non_heartbeat(f));
  board.close_pty();  // unplug: the port vanishes
  ASSERT_TRUE(eventually([&] { return !dev.health().connected; }));
  EXPECT_GE(dev.health().write_errors, 1u);
  for (uint32_t i = 2; i < 50; ++i) dev.write(servo_cmd(i));  // the loop keeps running meanwhile
  board.open_pty();                                           // replug (a new pty behind the same path)
  ASSERT_TRUE(eventually([&] { return dev.health().connected; }));
  expect_greeting(board);  // neutral first after every reconnect
  EXPECT_EQ(dev.health().reconnects, 1u);
  dev.write(servo_cmd(60));
  ASSERT_TRUE(board.next_non_heartbeat(f));
  EXPECT_EQ(f.type, wire::kServo);
  ServoCommand c;
  ASSERT_TRUE(wire::decode_pulses(f, c));
  EXPECT_EQ(c.pulse_us, servo_cmd(60).pulse_us);
  dev.stop();
}

// Every frame sent waits for its ACK; one the board does not acknowledge within ack_timeout_s counts.
TEST_F(SerialDeviceTest, CountsAckTimeoutsWhenTheBoardStopsAcknowledging) {
  FakeBoard board(link_);
  SerialDeviceParams p = params();
  p.ack_timeout_s = 0.3;  // generous: the test thread plays the board on a shared machine
  SerialDevice dev(p, neutral_cmd());
  dev.start();
  expect_greeting(board);
  for (uint32_t i = 1; i <= 5; ++i) {
    dev.write(servo_cmd(i));
    wire::Frame f;
    ASSERT_TRUE(board.next_non_heartbeat(f));
  }
  ASSERT_TRUE(eventually([&] { return dev.health().acks >= 7; }));
  EXPECT_EQ(dev.health().ack_timeouts, 0u) << "every frame so far was acknowledged at once";
  board.send_acks = false;  // the board still reads, but answers nothing
  for (uint32_t i = 6; i <= 10; ++i) {
    dev.write(servo_cmd(i));
    wire::Frame f;
    ASSERT_TRUE(board.next_non_heartbeat(f));
  }
  EXPECT_TRUE(eventually([&] { return dev.health().ack_timeouts >= 5; })) << dev.health().ack_timeouts;
  EXPECT_TRUE(dev.health().connected) << "a silent board is counted, not a link fault";
  dev.stop();
}

TEST_F(SerialDeviceTest, WriteNeverAllocates) {
  FakeBoard board(link_);
  SerialDevice dev(params(), neutral_cmd());
  dev.start();
  hapticd::test::AllocCounter counter;
  for (uint32_t i = 1; i <= 2000; ++i) {
    dev.write(servo_cmd(i % 100));
    if (i % 500 == 0) dev.neutral();
    (void)dev.health();
  }
  EXPECT_EQ(counter.allocations(), 0u);
  dev.stop();
}

TEST(SerialDeviceSpec, Parses) {
  const SerialDeviceParams p = parse_serial_device_spec("serial:/dev/ttyACM0@57600");
  EXPECT_EQ(p.path, "/dev/ttyACM0");
  EXPECT_EQ(p.baud, 57600);
  EXPECT_EQ(parse_serial_device_spec("/dev/ttyUSB1").baud, 115200);
  EXPECT_THROW(parse_serial_device_spec("serial:/dev/ttyACM0@fast"), InputError);
  EXPECT_EQ(parse_serial_device_spec("serial:/dev/ttyACM0@12345").baud, 12345);   // termios2 at open
  EXPECT_THROW(parse_serial_device_spec("serial:/dev/ttyACM0@100"), InputError);  // below kMinSerialBaud
  EXPECT_THROW(parse_serial_device_spec("serial:@115200"), InputError);
}

TEST(SerialDeviceStart, MissingPortIsARuntimeFailure) {
  SerialDeviceParams p;
  p.path = "/nonexistent/ttyNOPE";
  SerialDevice dev(p, neutral_cmd());
  EXPECT_THROW(dev.start(), RuntimeFailure);
}

}  // namespace
}  // namespace hapticd::device

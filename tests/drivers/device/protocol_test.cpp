// The servo-board wire protocol: CRC vector, round trips, resynchronisation after corruption.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "drivers/device/serial/servo_protocol.h"

namespace hapticd::device::wire {
namespace {

ServoCommand sample(uint16_t base) {
  ServoCommand c;
  c.device_count = 5;
  for (size_t k = 0; k < 5; ++k)
    for (size_t s = 0; s < 3; ++s) c.pulse_us[k][s] = static_cast<uint16_t>(base + 10 * k + s);
  return c;
}

TEST(ServoProtocol, CrcCheckValue) {
  const uint8_t v[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc16_ccitt(v, sizeof v), 0x29B1);
}

TEST(ServoProtocol, ServoFrameLayout) {
  ServoCommand c;
  c.device_count = 1;
  c.pulse_us[0] = {1500, 0x0102, 2100};
  std::array<uint8_t, kMaxFrame> buf{};
  const size_t n = encode_pulses(kServo, 7, c, buf.data());
  ASSERT_EQ(n, 6u + 2u + 6u + 2u);
  const std::vector<uint8_t> head(buf.begin(), buf.begin() + 10);
  EXPECT_EQ(head, (std::vector<uint8_t>{0xA5, 0x5A, 1, 0x01, 7, 8, 1, 3, 0xDC, 0x05}));
  EXPECT_EQ(buf[10], 0x02);
  EXPECT_EQ(buf[11], 0x01);
  const uint16_t crc = crc16_ccitt(buf.data() + 2, n - 4);
  EXPECT_EQ(buf[n - 2], crc & 0xFF);
  EXPECT_EQ(buf[n - 1], crc >> 8);
}

TEST(ServoProtocol, RoundTripAndResync) {
  std::vector<uint8_t> stream;
  std::array<uint8_t, kMaxFrame> buf{};
  const int frames = 200;
  size_t frame_bytes = 0;
  for (int i = 0; i < frames; ++i) {
    const size_t n = encode_pulses(i % 10 == 0 ? kNeutral : kServo, static_cast<uint8_t>(i),
                                   sample(static_cast<uint16_t>(1000 + i)), buf.data());
    frame_bytes = n;
    stream.insert(stream.end(), buf.begin(), buf.begin() + static_cast<long>(n));
  }
  ASSERT_EQ(frame_bytes, 40u);  // 5 devices: 6 header + 2 + 30 pulses + 2 CRC
  // corrupt one byte in every 7th frame
  std::vector<bool> corrupted(frames, false);
  for (int i = 3; i < frames; i += 7) {
    stream[static_cast<size_t>(i) * frame_bytes + 9] ^= 0x10;
    corrupted[static_cast<size_t>(i)] = true;
  }
  Parser p;
  int good = 0;
  for (uint8_t b : stream) {
    if (!p.push(b)) continue;
    const Frame& f = p.frame();
    ASSERT_FALSE(corrupted[f.seq]) << "corrupted frame accepted";
    ServoCommand c;
    ASSERT_TRUE(decode_pulses(f, c));
    EXPECT_EQ(c.pulse_us[4][2], 1000 + f.seq + 42);
    EXPECT_EQ(c.neutral, f.seq % 10 == 0);
    ++good;
  }
  int intact = 0;
  for (bool c : corrupted) intact += !c;
  EXPECT_EQ(good, intact);  // every intact frame recovered
  EXPECT_GT(p.crc_errors(), 0u);
}

TEST(ServoProtocol, AckRoundTrip) {
  std::array<uint8_t, kMaxFrame> buf{};
  const size_t n = encode_ack(3, kServo, 9, kAckAtNeutral, 513, buf.data());
  Parser p;
  bool got = false;
  for (size_t i = 0; i < n; ++i) got = p.push(buf[i]);
  ASSERT_TRUE(got);
  EXPECT_EQ(p.frame().type, kAck);
  EXPECT_EQ(p.frame().payload[1], 9);
  EXPECT_EQ(p.frame().payload[3] | (p.frame().payload[4] << 8), 513);
}

TEST(ServoProtocol, RandomNoiseNeverYieldsAFrame) {
  std::mt19937 rng(1);
  Parser p;
  int frames = 0;
  for (int i = 0; i < 200000; ++i) frames += p.push(static_cast<uint8_t>(rng()));
  EXPECT_EQ(frames, 0);  // a 16-bit CRC plus sync/version/length checks: ~1e-7 per candidate
}

}  // namespace
}  // namespace hapticd::device::wire

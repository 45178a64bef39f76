// The serial glove driver over a pseudo-terminal (the pty glove): paced streams at 57600 bps and
// 1 Mbaud, commands and acks, corruption with the counts checked, silence → tracking lost, unplug and
// replug, and a read() that never blocks or allocates.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "drivers/glove/serial/serial_glove.h"
#include "drivers/serial/serial_port.h"
#include "engine/core/error.h"
#include "tests/drivers/glove/glove_test_util.h"
#include "tests/drivers/glove/pty_glove.h"
#include "tests/support/alloc_counter.h"
#include "tests/support/wait_for.h"

namespace hapticd::glove {
namespace {

using test::PtyGlove;
using test::random_frame;
using test::same_frame;

std::string temp_link(const char* name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir ? dir : "/tmp") + "/hapticd-glove-" + std::to_string(::getpid()) + "-" + name;
}

using hapticd::test::wait_for;

// Reads frames until n have arrived (or the deadline).
std::vector<GloveFrame> collect(SerialGlove& g, size_t n, double seconds = 10.0) {
  std::vector<GloveFrame> got;
  std::vector<GloveFrame> buf(2048);
  wait_for(
      [&] {
        const int k = g.read(buf.data(), static_cast<int>(buf.size()));
        got.insert(got.end(), buf.begin(), buf.begin() + k);
        return got.size() >= n;
      },
      seconds);
  return got;
}

SerialGloveParams params_for(const PtyGlove& fake, int baud) {
  SerialGloveParams p;
  p.path = fake.link();
  p.baud = baud;
  p.ring_frames = 1024;
  p.reopen_interval_s = 0.02;
  return p;
}

void stream_at(int baud, int n_frames) {
  PtyGlove fake(temp_link(("b" + std::to_string(baud)).c_str()));
  fake.set_pace_baud(baud);
  SerialGlove g(params_for(fake, baud));
  g.start();
  EXPECT_EQ(g.describe(), "serial:" + fake.link() + "@" + std::to_string(baud));
  std::mt19937 rng(static_cast<unsigned>(baud));
  std::vector<GloveFrame> sent;
  for (int i = 0; i < n_frames; ++i) {
    sent.push_back(random_frame(rng, 12, static_cast<uint32_t>(i), 10000u * static_cast<uint32_t>(i)));
    fake.send_frame(sent.back());
  }
  const std::vector<GloveFrame> got = collect(g, sent.size());
  ASSERT_EQ(got.size(), sent.size());
  for (size_t i = 0; i < sent.size(); ++i) {
    EXPECT_TRUE(same_frame(got[i], sent[i])) << i;
    EXPECT_GT(got[i].host_time_ns, 0);
  }
  for (size_t i = 1; i < got.size(); ++i) EXPECT_GE(got[i].host_time_ns, got[i - 1].host_time_ns);
  const GloveHealth h = g.health();
  EXPECT_EQ(h.frames_received, sent.size());
  EXPECT_EQ(h.frames_dropped, 0u);
  EXPECT_EQ(h.frames_corrupt, 0u);
  EXPECT_TRUE(h.connected);
  EXPECT_EQ(h.sensor_count, 12);
  // the driver sent START on open; the fake acknowledged it
  EXPECT_TRUE(wait_for([&] { return fake.commands_received(GW_T_CMD_START) >= 1 && g.acks_received() >= 1; }));
  g.stop();
}

TEST(SerialGloveTest, StreamsAt57600Baud) { stream_at(57600, 25); }     // ~1.2 s of paced frames
TEST(SerialGloveTest, StreamsAt1MegaBaud) { stream_at(1000000, 300); }  // ~0.85 s

TEST(SerialGloveTest, ConfiguresStandardAndNonStandardBaudRates) {
  PtyGlove fake(temp_link("baud"));
  for (int baud : {57600, 115200, 1000000, 250000, 333333}) {
    std::string error;
    const int fd = serial::open_port(fake.link(), baud, &error);
    ASSERT_GE(fd, 0) << error;
    EXPECT_EQ(serial::get_baud(fd), baud);
    ::close(fd);
  }
  std::string error;
  EXPECT_LT(serial::open_port(temp_link("missing"), 57600, &error), 0);
  EXPECT_NE(error.find("missing"), std::string::npos);
}

TEST(SerialGloveTest, ParsesSpecs) {
  SerialGloveParams p = parse_serial_spec("serial:/dev/ttyUSB0@57600");
  EXPECT_EQ(p.path, "/dev/ttyUSB0");
  EXPECT_EQ(p.baud, 57600);
  EXPECT_EQ(parse_serial_spec("/dev/ttyACM1").baud, 500000);
  EXPECT_THROW(parse_serial_spec("serial:/dev/ttyUSB0@fast"), InputError);
  EXPECT_THROW(parse_serial_spec("serial:"), InputError);
  SerialGlove g(parse_serial_spec(temp_link("nothing-here")));
  EXPECT_THROW(g.start(), RuntimeFailure);
}

TEST(SerialGloveTest, CommandsAreAcknowledgedWithTheirToken) {
  PtyGlove fake(temp_link("cmd"));
  SerialGloveParams p = params_for(fake, 500000);
  p.send_start = false;
  SerialGlove g(p);
  g.start();
  const uint8_t t1 = g.send_command(GW_T_CMD_SET_RANGES, {1, 3, 5});
  ASSERT_TRUE(wait_for([&] { return g.acks_received() == 1; }));
  EXPECT_EQ(g.last_ack_token(), t1);
  const uint8_t t2 = g.send_command(GW_T_CMD_IDENTIFY);
  ASSERT_TRUE(wait_for([&] { return g.acks_received() == 2; }));
  EXPECT_EQ(g.last_ack_token(), t2);
  EXPECT_EQ(fake.commands_received(GW_T_CMD_SET_RANGES), 1);
  EXPECT_EQ(fake.commands_received(GW_T_CMD_START), 0);
  g.stop();
  // stop() tells the glove to stop streaming
  EXPECT_TRUE(wait_for([&] { return fake.commands_received(GW_T_CMD_STOP) == 1; }));
}

TEST(SerialGloveTest, RecoversFromCorruptionAndCountsIt) {
  PtyGlove fake(temp_link("corrupt"));
  fake.set_pace_baud(1000000);
  SerialGlove g(params_for(fake, 1000000));
  g.start();
  std::mt19937 rng(7);
  std::vector<GloveFrame> sent;
  std::vector<GloveFrame> expect;
  int corrupted = 0, omitted = 0;
  for (int i = 0; i < 200; ++i) {
    sent.push_back(random_frame(rng, 11, static_cast<uint32_t>(i), 5000u * static_cast<uint32_t>(i)));
    const GloveFrame& f = sent.back();
    std::vector<uint8_t> b = PtyGlove::encode(f);
    if (i == 10) {
      b[100] ^= 0x10;  // bit flip
      ++corrupted;
    } else if (i == 20) {
      b.erase(b.begin() + 30);  // dropped byte
      ++corrupted;
    } else if (i == 30) {
      b.insert(b.begin() + 200, 0x5A);  // inserted byte
      ++corrupted;
    } else if (i == 40) {
      b.resize(120);  // truncated frame
      ++corrupted;
    } else if (i == 50 || i == 51) {
      b.clear();  // never sent: a gap in the sequence
      ++omitted;
    } else if (i == 60) {
      b[4] ^= 0x01;  // length field
      ++corrupted;
    } else {
      expect.push_back(f);
    }
    if (i == 100) {  // a burst: 20 frames written at once, no pacing
      fake.set_pace_baud(0);
    } else if (i == 120) {
      fake.set_pace_baud(1000000);
    }
    fake.send_bytes(b);
  }
  const std::vector<GloveFrame> got = collect(g, expect.size());
  ASSERT_EQ(got.size(), expect.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_TRUE(same_frame(got[i], expect[i])) << i;
  const GloveHealth h = g.health();
  EXPECT_EQ(h.frames_received, expect.size());
  EXPECT_EQ(h.frames_dropped, static_cast<uint64_t>(corrupted + omitted));
  EXPECT_GE(h.frames_corrupt, static_cast<uint64_t>(corrupted));
  EXPECT_LE(h.frames_corrupt, static_cast<uint64_t>(corrupted) + 3u);  // a few false syncs at most
  EXPECT_GT(h.bytes_discarded, 0u);
  g.stop();
}

TEST(SerialGloveTest, RandomByteFaultsNeverYieldACorruptFrame) {
  PtyGlove fake(temp_link("faults"), 11);
  SerialGlove g(params_for(fake, 1000000));
  g.start();
  std::mt19937 rng(8);
  std::vector<GloveFrame> sent;
  size_t intact = 0;
  const test::ByteFaults faults{0.003, 0.003, 0.003};
  for (int i = 0; i < 600; ++i) {
    sent.push_back(random_frame(rng, 6, static_cast<uint32_t>(i), 1000u * static_cast<uint32_t>(i)));
    intact += fake.send_frame(sent.back(), faults) ? 1 : 0;
    if (i % 50 == 49) std::this_thread::sleep_for(std::chrono::milliseconds(2));  // let the reader keep up
  }
  // the last frame is always sent clean, so we know when the stream has been read
  const GloveFrame last = random_frame(rng, 6, 600, 600000);
  fake.send_frame(last);
  std::vector<GloveFrame> got;
  std::vector<GloveFrame> buf(2048);
  ASSERT_TRUE(wait_for([&] {
    const int k = g.read(buf.data(), static_cast<int>(buf.size()));
    got.insert(got.end(), buf.begin(), buf.begin() + k);
    return !got.empty() && got.back().sequence == 600;
  }));
  got.pop_back();
  for (const GloveFrame& f : got) {
    ASSERT_LT(f.sequence, sent.size());
    EXPECT_TRUE(same_frame(f, sent[f.sequence])) << f.sequence;
  }
  EXPECT_GE(got.size(), intact * 98 / 100);
  EXPECT_LE(got.size(), intact);
  g.stop();
}

TEST(SerialGloveTest, SilenceLosesTrackingAndAFrameRegainsIt) {
  PtyGlove fake(temp_link("silence"));
  SerialGloveParams p = params_for(fake, 500000);
  SerialGlove g(p);
  g.set_tracking_timeout(1.0);
  EXPECT_EQ(g.tracking_timeout(), 1.0);
  g.start();
  std::mt19937 rng(9);
  fake.send_frame(random_frame(rng, 5, 0, 0));
  ASSERT_EQ(collect(g, 1).size(), 1u);
  EXPECT_FALSE(g.health().tracking_lost);
  ASSERT_TRUE(wait_for([&] { return g.health().tracking_lost; }));
  EXPECT_TRUE(g.health().connected);
  EXPECT_GT(g.health().seconds_since_last_frame, 1.0);
  fake.send_frame(random_frame(rng, 5, 1, 10000));
  ASSERT_EQ(collect(g, 1).size(), 1u);
  EXPECT_FALSE(g.health().tracking_lost);
  g.stop();
}

TEST(SerialGloveTest, SurvivesUnplugAndReplug) {
  PtyGlove fake(temp_link("replug"));
  fake.set_pace_baud(1000000);
  SerialGlove g(params_for(fake, 1000000));
  g.start();
  std::mt19937 rng(10);
  for (uint32_t i = 0; i < 10; ++i) fake.send_frame(random_frame(rng, 12, 100 + i, 1000 * i));
  ASSERT_EQ(collect(g, 10).size(), 10u);

  fake.send_truncated(random_frame(rng, 12, 110, 0), 90);  // unplugged mid-frame
  fake.unplug();
  ASSERT_TRUE(wait_for([&] { return !g.health().connected; }));
  EXPECT_TRUE(g.health().tracking_lost);
  GloveFrame out[4];
  {
    hapticd::test::AllocCounter c;
    for (int i = 0; i < 100; ++i) EXPECT_EQ(g.read(out, 4), 0);
    EXPECT_EQ(c.allocations(), 0u);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the driver retries a missing path

  fake.replug();  // the Nano rebooted: its sequence starts again at 0
  ASSERT_TRUE(wait_for([&] { return g.health().connected; }));
  EXPECT_EQ(g.health().reconnects, 1u);
  std::vector<GloveFrame> sent;
  for (uint32_t i = 0; i < 10; ++i) {
    sent.push_back(random_frame(rng, 12, i, 1000 * i));
    fake.send_frame(sent.back());
  }
  const std::vector<GloveFrame> got = collect(g, 10);
  ASSERT_EQ(got.size(), 10u);
  for (size_t i = 0; i < 10; ++i) {
    GloveFrame e = sent[i];
    EXPECT_TRUE(same_frame(got[i], e)) << i;
  }
  const GloveHealth h = g.health();
  EXPECT_FALSE(h.tracking_lost);
  EXPECT_EQ(h.frames_received, 20u);
  EXPECT_EQ(h.frames_dropped, 0u);  // neither the half frame nor the restart counts as lost frames
  EXPECT_TRUE(wait_for([&] { return fake.commands_received(GW_T_CMD_START) >= 1; }));  // START again
  g.stop();
}

TEST(SerialGloveTest, ReadTakesTheNewestFramesWithoutAllocating) {
  PtyGlove fake(temp_link("newest"));
  SerialGlove g(params_for(fake, 1000000));
  g.start();
  std::mt19937 rng(12);
  for (uint32_t i = 0; i < 50; ++i) fake.send_frame(random_frame(rng, 12, i, 1000 * i));
  ASSERT_TRUE(wait_for([&] { return g.health().frames_received == 50; }));
  GloveFrame out[4];
  int n = 0;
  GloveHealth h;
  {
    hapticd::test::AllocCounter c;
    n = g.read(out, 4);
    h = g.health();
    EXPECT_EQ(c.allocations(), 0u);
  }
  ASSERT_EQ(n, 4);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(out[i].sequence, 46u + static_cast<uint32_t>(i));
  EXPECT_EQ(h.frames_overrun, 46u);
  EXPECT_EQ(g.read(out, 4), 0);
  g.stop();
}

}  // namespace
}  // namespace hapticd::glove

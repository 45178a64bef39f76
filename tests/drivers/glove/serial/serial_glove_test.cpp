// The serial glove driver over a pseudo-terminal (the pty glove): paced streams at 57600 bps and
// 1 Mbaud, commands and acks, corruption with the counts checked, silence → tracking lost, unplug and
// replug, and a read() that never blocks or allocates.
#include <gtest/gtest.h>

#include <pty.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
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
  ASSERT_TRUE(wait_for([&] { return !g.awaiting_identity(); }));  // its IDENTITY confirmed the ranges
  EXPECT_FALSE(g.ranges_mismatch());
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

namespace hapticd::glove {
namespace {

// A glove at the firmware's default ±2000 °/s streams a known rate; the driver reports the ranges from
// IDENTITY and the counts decode to the true rate (before: the fixed ±250 °/s scale read 8× too small).
TEST(SerialGloveRangesTest, DecodesTheTrueRateWithTheReportedRanges) {
  PtyGlove fake(temp_link("rate2000"));
  SerialGlove g(params_for(fake, 1000000));
  EXPECT_FALSE(g.sensor_ranges());
  g.start();
  ASSERT_TRUE(g.sensor_ranges());
  const SensorRanges r = *g.sensor_ranges();
  EXPECT_EQ(r.acc, AccRange::k4g);
  EXPECT_EQ(r.gyro, GyroRange::k2000dps);
  EXPECT_EQ(r.mag, MagGain::k1_3Ga);
  EXPECT_EQ(fake.commands_received(GW_T_CMD_IDENTIFY), 1);
  EXPECT_EQ(fake.commands_received(GW_T_CMD_SET_RANGES), 0);  // nothing requested: nothing set
  const double true_rate_dps = 300.0;                         // a quick finger flexion
  std::mt19937 rng(3);
  GloveFrame f = random_frame(rng, 1, 0, 0);
  f.sensors[0].gyr[2] = static_cast<int16_t>(std::lround(true_rate_dps * gyro_counts_per_dps(GyroRange::k2000dps)));
  fake.send_frame(f);
  const std::vector<GloveFrame> got = collect(g, 1);
  ASSERT_EQ(got.size(), 1u);
  const double now_dps = rad_to_deg(got[0].sensors[0].gyr[2] * r.gyr_rad_s_per_count());
  const double fixed_dps = rad_to_deg(got[0].sensors[0].gyr[2] * SensorRanges{}.gyr_rad_s_per_count());
  std::printf("[figure] %g °/s on a ±2000 °/s glove decodes to %.2f °/s (was %.2f °/s with the fixed ±250 °/s)\n",
              true_rate_dps, now_dps, fixed_dps);
  EXPECT_NEAR(now_dps, true_rate_dps, 0.05);
  EXPECT_NEAR(fixed_dps, true_rate_dps / 8, 0.05);
  g.stop();
}

TEST(SerialGloveRangesTest, SceneValuesMapToCodesAndOthersAreRefused) {
  EXPECT_EQ(acc_range_from_g(16), AccRange::k16g);
  EXPECT_EQ(gyro_range_from_dps(500), GyroRange::k500dps);
  EXPECT_EQ(mag_gain_from_Ga(4.7), MagGain::k4_7Ga);
  EXPECT_THROW(acc_range_from_g(3), InputError);
  EXPECT_THROW(gyro_range_from_dps(300), InputError);
  EXPECT_THROW(mag_gain_from_Ga(1.0), InputError);
  EXPECT_EQ(describe_ranges({AccRange::k16g, GyroRange::k250dps, MagGain::k0_88Ga}), "±16 g, ±250 °/s, ±0.88 Ga");
}

SerialGloveParams requesting(const PtyGlove& fake, AccRange acc, GyroRange gyro) {
  SerialGloveParams p = params_for(fake, 1000000);
  p.ranges.acc = acc;
  p.ranges.gyro = gyro;
  p.answer_timeout_s = 0.2;
  return p;
}

TEST(SerialGloveRangesTest, SetsTheRequestedRangesAndKeepsTheRest) {
  PtyGlove fake(temp_link("set"));
  SerialGlove g(requesting(fake, AccRange::k8g, GyroRange::k1000dps));
  g.start();
  ASSERT_TRUE(g.sensor_ranges());
  EXPECT_EQ(g.sensor_ranges()->acc, AccRange::k8g);
  EXPECT_EQ(g.sensor_ranges()->gyro, GyroRange::k1000dps);
  EXPECT_EQ(g.sensor_ranges()->mag, MagGain::k1_3Ga);  // not requested: the glove's
  EXPECT_EQ(fake.gyro_range(), 2);
  EXPECT_EQ(fake.commands_received(GW_T_CMD_SET_RANGES), 1);
  EXPECT_EQ(fake.commands_received(GW_T_CMD_IDENTIFY), 2);  // before and after SET_RANGES
  g.stop();
}

std::string start_error(SerialGlove& g) {
  try {
    g.start();
  } catch (const RuntimeFailure& e) {
    return e.what();
  }
  return "";
}

TEST(SerialGloveRangesTest, AGloveThatRefusesOrKeepsOtherRangesIsAnErrorNamingBoth) {
  {
    PtyGlove fake(temp_link("refuse"));
    fake.on_set_ranges(PtyGlove::OnSetRanges::kRefuse);
    SerialGlove g(requesting(fake, AccRange::k8g, GyroRange::k2000dps));
    const std::string e = start_error(g);
    EXPECT_NE(e.find("refused SET_RANGES ±8 g, ±2000 °/s, ±1.3 Ga (bad argument)"), std::string::npos) << e;
    EXPECT_NE(e.find("it reports ±4 g, ±2000 °/s, ±1.3 Ga"), std::string::npos) << e;
    EXPECT_EQ(fake.commands_received(GW_T_CMD_START), 0);  // never streams with the wrong scale
  }
  {
    PtyGlove fake(temp_link("ignore"));
    fake.on_set_ranges(PtyGlove::OnSetRanges::kIgnore);
    SerialGlove g(requesting(fake, AccRange::k2g, GyroRange::k250dps));
    const std::string e = start_error(g);
    EXPECT_NE(e.find("reports ±4 g, ±2000 °/s, ±1.3 Ga after SET_RANGES; the scene requested ±2 g, ±250 °/s, ±1.3 Ga"),
              std::string::npos)
        << e;
  }
}

TEST(SerialGloveRangesTest, Firmware10NeedsEveryRangeGiven) {
  PtyGlove fake(temp_link("v10"));
  fake.identity_v10(true);
  {
    SerialGlove g(params_for(fake, 1000000));
    EXPECT_NE(start_error(g).find("firmware 1.0 does not report its ranges"), std::string::npos);
  }
  SerialGloveParams p = requesting(fake, AccRange::k2g, GyroRange::k500dps);
  p.ranges.mag = MagGain::k1_9Ga;
  SerialGlove g(p);
  g.start();  // all three given and acknowledged: those are the scales
  ASSERT_TRUE(g.sensor_ranges());
  EXPECT_EQ(g.sensor_ranges()->gyro, GyroRange::k500dps);
  EXPECT_EQ(g.sensor_ranges()->mag, MagGain::k1_9Ga);
  g.stop();
}

TEST(SerialGloveRangesTest, APortWhereNothingAnswersIsAnError) {
  int master = -1, slave = -1;
  char name[256] = {};
  ASSERT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0);
  SerialGloveParams p;
  p.path = name;
  p.answer_timeout_s = 0.05;
  p.answer_tries = 2;
  SerialGlove g(p);
  const std::string e = start_error(g);
  EXPECT_NE(e.find("no answer to IDENTIFY (2 tries"), std::string::npos) << e;
  ::close(master);
  ::close(slave);
}

// After a reboot into other ranges (the scene's request lost, here refused) the driver drops DATA and
// reports tracking lost instead of decoding with the wrong scale.
TEST(SerialGloveRangesTest, AReconnectedGloveWithOtherRangesLosesTracking) {
  PtyGlove fake(temp_link("reboot"));
  SerialGlove g(requesting(fake, AccRange::k8g, GyroRange::k2000dps));
  g.start();
  EXPECT_EQ(g.sensor_ranges()->acc, AccRange::k8g);
  fake.unplug();
  ASSERT_TRUE(wait_for([&] { return !g.health().connected; }));
  fake.set_ranges(1, 3, 1);  // rebooted to the defaults
  fake.on_set_ranges(PtyGlove::OnSetRanges::kIgnore);
  fake.replug();
  ASSERT_TRUE(wait_for([&] { return g.ranges_mismatch(); }));
  std::mt19937 rng(5);
  for (uint32_t i = 0; i < 5; ++i) fake.send_frame(random_frame(rng, 2, i, 1000 * i));
  ASSERT_TRUE(wait_for([&] { return g.health().frames_dropped >= 5; }));
  GloveFrame out[8];
  EXPECT_EQ(g.read(out, 8), 0);
  EXPECT_TRUE(g.health().tracking_lost);
  g.stop();
}

// A watchdog reset without a replug: the sequence jumps back, the glove is at its defaults again. The
// driver sets the scene's ranges again and drops DATA until IDENTITY confirms them, then streams on.
TEST(SerialGloveRangesTest, AGloveRestartIsAskedAgainBeforeItsFramesCount) {
  PtyGlove fake(temp_link("restart"));
  SerialGlove g(requesting(fake, AccRange::k8g, GyroRange::k2000dps));
  g.start();
  std::mt19937 rng(6);
  for (uint32_t i = 0; i < 5; ++i) fake.send_frame(random_frame(rng, 2, 1000 + i, 1000 * i));
  ASSERT_EQ(collect(g, 5).size(), 5u);
  fake.set_ranges(1, 3, 1);                     // the reset put the chips back to the firmware's defaults
  fake.send_frame(random_frame(rng, 2, 0, 0));  // sequence 0 after 1004: a restart
  ASSERT_TRUE(wait_for([&] { return fake.commands_received(GW_T_CMD_SET_RANGES) == 2; }));
  ASSERT_TRUE(wait_for([&] { return !g.awaiting_identity(); }));
  EXPECT_FALSE(g.ranges_mismatch());
  EXPECT_EQ(fake.gyro_range(), 3);
  fake.send_frame(random_frame(rng, 2, 1, 1000));
  ASSERT_EQ(collect(g, 1).size(), 1u);
  const GloveHealth h = g.health();
  EXPECT_EQ(h.frames_received, 6u);
  EXPECT_EQ(h.frames_dropped, 1u);  // the restart frame itself, decoded before the ranges were confirmed
  g.stop();
}

// A DATA frame with no sensors proves the link but not the hand: tracking is lost after the timeout.
TEST(SerialGloveTest, FramesWithoutSensorsDoNotKeepTrackingAlive) {
  PtyGlove fake(temp_link("empty"));
  SerialGlove g(params_for(fake, 1000000));
  g.set_tracking_timeout(0.05);
  g.start();
  std::mt19937 rng(8);
  fake.send_frame(random_frame(rng, 3, 0, 0));
  ASSERT_EQ(collect(g, 1).size(), 1u);
  EXPECT_FALSE(g.health().tracking_lost);
  uint32_t seq = 1;
  const bool lost = wait_for([&] {
    fake.send_frame(random_frame(rng, 0, seq, 1000 * seq));
    ++seq;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return g.health().tracking_lost;
  });
  EXPECT_TRUE(lost);
  EXPECT_GT(g.health().frames_received, 1u);  // the empty frames arrived and were delivered
  g.stop();
}

}  // namespace
}  // namespace hapticd::glove

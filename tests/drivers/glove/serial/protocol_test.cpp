// The glove wire protocol: test vectors from an independent encoder, round trips, the stream parser's
// resynchronisation, and recovery under 1 % byte corruption (prints the figure).
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <random>
#include <vector>

#include "drivers/glove/serial/protocol.h"
#include "tests/drivers/glove/glove_test_util.h"
#include "tests/drivers/glove/wire_vectors.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::glove {
namespace {

using test::random_frame;
using test::same_frame;
using test::vector_sensor;

std::vector<uint8_t> encode(const GloveFrame& f) {
  std::vector<uint8_t> out(GW_MAX_FRAME);
  out.resize(encode_data_frame(f, out.data(), out.size()));
  return out;
}

GloveFrame vector_frame(uint32_t seq, uint64_t t, int n) {
  GloveFrame f;
  f.sequence = seq;
  f.glove_time_us = t;
  f.sensor_count = static_cast<uint8_t>(n);
  for (int i = 0; i < n; ++i) f.sensors[static_cast<size_t>(i)] = vector_sensor(i);
  return f;
}

TEST(GloveWireTest, Crc16CcittFalseCheckValue) {
  const uint8_t msg[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(gw_crc16(msg, sizeof msg), 0x29B1);
  EXPECT_EQ(gw_crc16(msg, 0), 0xFFFF);
}

TEST(GloveWireTest, EncoderMatchesIndependentVectors) {
  EXPECT_EQ(encode(vector_frame(0x1234, 0x89ABCDEF, 1)),
            std::vector<uint8_t>(std::begin(kVecData1), std::end(kVecData1)));
  EXPECT_EQ(encode(vector_frame(0xFFFF, 4000000000u, 12)),
            std::vector<uint8_t>(std::begin(kVecData12), std::end(kVecData12)));
  EXPECT_EQ(encode(vector_frame(7, 0, 0)), std::vector<uint8_t>(std::begin(kVecData0), std::end(kVecData0)));
  std::vector<uint8_t> buf(64);
  buf.resize(gw_encode_ack(buf.data(), buf.size(), 0x42, GW_T_CMD_SET_RANGES, GW_ACK_OK));
  EXPECT_EQ(buf, std::vector<uint8_t>(std::begin(kVecAck), std::end(kVecAck)));
  const uint8_t token = 9;
  buf.assign(64, 0);
  buf.resize(gw_encode_frame(buf.data(), buf.size(), GW_T_CMD_START, &token, 1));
  EXPECT_EQ(buf, std::vector<uint8_t>(std::begin(kVecCmdStart), std::end(kVecCmdStart)));
  gw_identity id{};
  id.token = 5;
  id.fw_major = 1;
  id.fw_minor = 2;
  id.sensor_count = 12;
  id.sensor_mask = 0x0FFF;
  id.frame_rate_hz = 100;
  for (int i = 0; i < 12; ++i) id.mag_kind[i] = i < 6 ? GW_MAG_HMC5883L : GW_MAG_QMC5883L;
  id.acc_range = 1;
  id.gyro_range = 3;
  id.mag_gain = 1;
  buf.assign(64, 0);
  buf.resize(gw_encode_identity(buf.data(), buf.size(), &id));
  EXPECT_EQ(buf, std::vector<uint8_t>(std::begin(kVecIdentity), std::end(kVecIdentity)));
}

TEST(GloveWireTest, DecoderReadsVectors) {
  size_t len = 0;
  ASSERT_EQ(gw_check(kVecData12, sizeof kVecData12, &len), GW_FRAME_OK);
  EXPECT_EQ(len, sizeof kVecData12);
  GloveFrame f;
  ASSERT_TRUE(decode_data_frame(kVecData12, len, f));
  EXPECT_TRUE(same_frame(f, vector_frame(0xFFFF, 4000000000u, 12)));
  EXPECT_EQ(f.sensors[11].sensor_id, 12);
  EXPECT_EQ(f.sensors[2].mag[0], kMagOverflowCounts);
  EXPECT_EQ(f.sensors[2].status & kMagOverflow, kMagOverflow);

  uint8_t tok = 0, cmd = 0, res = 9;
  ASSERT_EQ(gw_check(kVecAck, sizeof kVecAck, &len), GW_FRAME_OK);
  ASSERT_TRUE(gw_decode_ack(gw_frame_payload(kVecAck), gw_frame_payload_len(kVecAck), &tok, &cmd, &res));
  EXPECT_EQ(tok, 0x42);
  EXPECT_EQ(cmd, GW_T_CMD_SET_RANGES);
  EXPECT_EQ(res, GW_ACK_OK);

  ASSERT_EQ(gw_check(kVecCmdSetRate, sizeof kVecCmdSetRate, &len), GW_FRAME_OK);
  EXPECT_EQ(gw_get_u16(gw_frame_payload(kVecCmdSetRate) + 1), 200);
  EXPECT_EQ(gw_get_u16(gw_frame_payload(kVecCmdSetRate) + 3), 75);

  gw_identity id{};
  ASSERT_EQ(gw_check(kVecIdentity, sizeof kVecIdentity, &len), GW_FRAME_OK);
  ASSERT_TRUE(gw_decode_identity(gw_frame_payload(kVecIdentity), gw_frame_payload_len(kVecIdentity), &id));
  EXPECT_EQ(id.sensor_mask, 0x0FFF);
  EXPECT_EQ(id.mag_kind[7], GW_MAG_QMC5883L);
  EXPECT_EQ(id.ranges_known, 1);
  EXPECT_EQ(id.acc_range, 1);
  EXPECT_EQ(id.gyro_range, 3);
  EXPECT_EQ(id.mag_gain, 1);
  // a firmware 1.0 IDENTITY (24 bytes, no ranges) is still accepted, with the ranges unknown
  gw_identity old{};
  ASSERT_EQ(gw_check(kVecIdentityV10, sizeof kVecIdentityV10, &len), GW_FRAME_OK);
  ASSERT_TRUE(gw_decode_identity(gw_frame_payload(kVecIdentityV10), gw_frame_payload_len(kVecIdentityV10), &old));
  EXPECT_EQ(old.ranges_known, 0);
  EXPECT_EQ(old.sensor_mask, 0x0FFF);
  // any other length is refused at the header
  std::vector<uint8_t> bad(std::begin(kVecIdentity), std::end(kVecIdentity));
  bad[4] = 25;
  EXPECT_EQ(gw_check(bad.data(), bad.size(), &len), GW_BAD_HEADER);
}

TEST(GloveWireTest, RejectsEveryMalformedField) {
  std::vector<uint8_t> v(std::begin(kVecData1), std::end(kVecData1));
  size_t len = 0;
  auto with = [&](size_t at, uint8_t value) {
    std::vector<uint8_t> w = v;
    w[at] = value;
    return w;
  };
  EXPECT_EQ(gw_check(with(0, 0xA4).data(), v.size(), &len), GW_BAD_SYNC);
  EXPECT_EQ(gw_check(with(1, 0x5B).data(), v.size(), &len), GW_BAD_SYNC);
  EXPECT_EQ(gw_check(with(2, 2).data(), v.size(), &len), GW_BAD_HEADER);     // version
  EXPECT_EQ(gw_check(with(3, 0x7F).data(), v.size(), &len), GW_BAD_HEADER);  // type
  EXPECT_EQ(gw_check(with(4, 30).data(), v.size(), &len), GW_BAD_HEADER);    // 30 - 7 not a multiple of 22
  EXPECT_EQ(gw_check(with(20, 0).data(), v.size(), &len), GW_BAD_CRC);
  EXPECT_EQ(gw_check(with(v.size() - 1, 0).data(), v.size(), &len), GW_BAD_CRC);  // Fletcher only
  EXPECT_EQ(gw_check(v.data(), v.size() - 1, &len), GW_NEED_MORE);
  EXPECT_EQ(gw_check(v.data(), 3, &len), GW_NEED_MORE);
  // a valid CRC over a bad payload: sensor count disagreeing with the length, reserved status bits
  GloveFrame f;
  std::vector<uint8_t> w = with(12, 2);  // count 2 in a 1-sensor payload
  gw_put_trailer(w.data(), gw_frame_payload_len(w.data()));
  EXPECT_EQ(gw_check(w.data(), w.size(), &len), GW_FRAME_OK);
  EXPECT_FALSE(decode_data_frame(w.data(), w.size(), f));
  w = with(14, 0x27);
  gw_put_trailer(w.data(), gw_frame_payload_len(w.data()));
  EXPECT_FALSE(decode_data_frame(w.data(), w.size(), f));
  w = with(13, 16);  // sensor id out of range
  gw_put_trailer(w.data(), gw_frame_payload_len(w.data()));
  EXPECT_FALSE(decode_data_frame(w.data(), w.size(), f));
}

TEST(GloveWireTest, RoundTripsRandomFramesOfEverySize) {
  std::mt19937 rng(1);
  for (int n = 0; n <= kMaxSensors; ++n) {
    for (int k = 0; k < 50; ++k) {
      const GloveFrame f = random_frame(rng, n, rng() & 0xFFFF, rng());
      const std::vector<uint8_t> bytes = encode(f);
      ASSERT_EQ(bytes.size(), data_frame_bytes(n));
      GloveFrame g;
      ASSERT_TRUE(decode_data_frame(bytes.data(), bytes.size(), g));
      ASSERT_TRUE(same_frame(f, g)) << n;
    }
  }
  GloveFrame bad = random_frame(rng, 3, 0, 0);
  bad.sensors[2].sensor_id = bad.sensors[1].sensor_id;
  uint8_t out[GW_MAX_FRAME];
  EXPECT_EQ(encode_data_frame(bad, out, sizeof out), 0u);
  EXPECT_EQ(encode_data_frame(random_frame(rng, 3, 0, 0), out, 20), 0u);
}

TEST(FrameParserTest, FindsFramesSplitAtEveryByteAndAmongGarbage) {
  std::mt19937 rng(2);
  std::vector<GloveFrame> sent;
  std::vector<uint8_t> stream = {0x00, GW_SYNC0, 0x13, GW_SYNC0, GW_SYNC1};  // garbage, false starts
  for (int i = 0; i < 40; ++i) {
    sent.push_back(random_frame(rng, i % 13, static_cast<uint32_t>(i), 1000u * static_cast<uint32_t>(i)));
    const auto b = encode(sent.back());
    stream.insert(stream.end(), b.begin(), b.end());
    if (i % 5 == 0) stream.push_back(0xA5);  // a stray sync byte between frames
  }
  for (size_t chunk : {size_t{1}, size_t{2}, size_t{7}, size_t{281}, size_t{4096}}) {
    FrameParser p;
    std::vector<GloveFrame> got;
    for (size_t at = 0; at < stream.size(); at += chunk) {
      p.feed(stream.data() + at, std::min(chunk, stream.size() - at), [&](const uint8_t* fr, size_t len) {
        GloveFrame g;
        ASSERT_TRUE(decode_data_frame(fr, len, g));
        got.push_back(g);
      });
    }
    ASSERT_EQ(got.size(), sent.size()) << "chunk " << chunk;
    for (size_t i = 0; i < sent.size(); ++i) EXPECT_TRUE(same_frame(got[i], sent[i]));
    EXPECT_EQ(p.stats().frames_ok, sent.size());
    EXPECT_GT(p.stats().bytes_discarded, 0u);
  }
}

TEST(FrameParserTest, ResyncsWithinOneFrameAfterTruncationDropAndInsertion) {
  std::mt19937 rng(3);
  const GloveFrame a = random_frame(rng, 12, 1, 10), b = random_frame(rng, 12, 2, 20), c = random_frame(rng, 5, 3, 30);
  const auto ea = encode(a), eb = encode(b), ec = encode(c);
  struct Case {
    const char* what;
    std::vector<uint8_t> stream;
  };
  std::vector<Case> cases;
  {  // a truncated to its first 100 bytes, then b
    std::vector<uint8_t> s(ea.begin(), ea.begin() + 100);
    s.insert(s.end(), eb.begin(), eb.end());
    cases.push_back({"truncated", s});
  }
  {  // one byte of a dropped
    std::vector<uint8_t> s = ea;
    s.erase(s.begin() + 50);
    s.insert(s.end(), eb.begin(), eb.end());
    cases.push_back({"dropped byte", s});
  }
  {  // one byte inserted into a
    std::vector<uint8_t> s = ea;
    s.insert(s.begin() + 50, 0x77);
    s.insert(s.end(), eb.begin(), eb.end());
    cases.push_back({"inserted byte", s});
  }
  {  // a's length field claims 16 sensors: the parser waits past b's start, fails the CRC, rescans
    std::vector<uint8_t> s = ea;
    gw_put_u16(s.data() + 4, GW_DATA_FIXED_BYTES + 16 * GW_SENSOR_BYTES);
    s.insert(s.end(), eb.begin(), eb.end());
    cases.push_back({"long length", s});
  }
  for (const Case& k : cases) {
    std::vector<uint8_t> s = k.stream;
    s.insert(s.end(), ec.begin(), ec.end());
    FrameParser p;
    std::vector<GloveFrame> got;
    p.feed(s.data(), s.size(), [&](const uint8_t* fr, size_t len) {
      GloveFrame g;
      ASSERT_TRUE(decode_data_frame(fr, len, g));
      got.push_back(g);
    });
    ASSERT_EQ(got.size(), 2u) << k.what;
    EXPECT_TRUE(same_frame(got[0], b)) << k.what;
    EXPECT_TRUE(same_frame(got[1], c)) << k.what;
    EXPECT_GE(p.stats().frames_corrupt, 1u) << k.what;
  }
}

// The figure: 1 % of bytes corrupted (each byte independently XOR-ed with a random non-zero value).
// Every accepted frame must equal the frame sent with its sequence number; intact frames (no
// corrupted byte in their span) must be recovered at >= 98 %.
TEST(FrameParserTest, OnePercentByteCorruptionRecoversIntactFramesAndAcceptsNoCorruptOne) {
  for (int n_sensors : {12, 11, 6, 5}) {
    std::mt19937 rng(100 + static_cast<unsigned>(n_sensors));
    constexpr int kFrames = 30000;
    std::vector<GloveFrame> sent;
    std::vector<uint8_t> stream;
    std::vector<std::pair<size_t, size_t>> spans;
    sent.reserve(kFrames);
    for (int i = 0; i < kFrames; ++i) {
      sent.push_back(
          random_frame(rng, n_sensors, static_cast<uint32_t>(i & 0xFFFF), 10000u * static_cast<uint32_t>(i)));
      const auto b = encode(sent.back());
      spans.emplace_back(stream.size(), b.size());
      stream.insert(stream.end(), b.begin(), b.end());
    }
    std::vector<bool> hit(stream.size(), false);
    std::bernoulli_distribution corrupt(0.01);
    std::uniform_int_distribution<int> flip(1, 255);
    for (size_t i = 0; i < stream.size(); ++i) {
      if (corrupt(rng)) {
        stream[i] ^= static_cast<uint8_t>(flip(rng));
        hit[i] = true;
      }
    }
    std::vector<bool> intact(kFrames, true);
    int n_intact = 0;
    for (int i = 0; i < kFrames; ++i) {
      for (size_t k = spans[static_cast<size_t>(i)].first;
           k < spans[static_cast<size_t>(i)].first + spans[static_cast<size_t>(i)].second; ++k)
        if (hit[k]) intact[static_cast<size_t>(i)] = false;
      n_intact += intact[static_cast<size_t>(i)] ? 1 : 0;
    }
    FrameParser p;
    int recovered = 0, accepted_corrupt = 0, decode_rejects = 0;
    std::vector<bool> seen(kFrames, false);
    p.feed(stream.data(), stream.size(), [&](const uint8_t* fr, size_t len) {
      GloveFrame g;
      if (!decode_data_frame(fr, len, g)) {
        ++decode_rejects;
        return;
      }
      const size_t i = g.sequence;  // kFrames < 65536: the sequence names the frame
      if (i >= sent.size() || !same_frame(g, sent[i]) || seen[i]) {
        ++accepted_corrupt;
        return;
      }
      seen[i] = true;
      if (intact[i]) ++recovered;
    });
    const double pct = 100.0 * recovered / std::max(1, n_intact);
    std::printf(
        "[figure] %2d sensors, 1%% bytes corrupted: %d/%d intact frames recovered (%.2f %%), "
        "%d corrupted frames accepted, %llu candidates rejected\n",
        n_sensors, recovered, n_intact, pct, accepted_corrupt,
        static_cast<unsigned long long>(p.stats().frames_corrupt));
    EXPECT_GE(pct, 98.0);
    EXPECT_EQ(accepted_corrupt, 0);
    EXPECT_GT(n_intact, 500);
  }
}

TEST(FrameParserTest, ParsingAllocatesNothing) {
  std::mt19937 rng(4);
  const auto b = encode(random_frame(rng, 12, 1, 1));
  FrameParser p;
  GloveFrame g;
  int n = 0;
  hapticd::test::AllocCounter c;
  for (int i = 0; i < 100; ++i)
    p.feed(b.data(), b.size(), [&](const uint8_t* fr, size_t len) { n += decode_data_frame(fr, len, g) ? 1 : 0; });
  EXPECT_EQ(c.allocations(), 0u);
  EXPECT_EQ(n, 100);
}

TEST(SequenceUnwrapperTest, ExtendsSequenceAndTimeAcrossWrapsAndCountsGaps) {
  SequenceUnwrapper u;
  auto r = u.update(65534, 0xFFFFFF00u);
  EXPECT_EQ(r.sequence, 65534u);
  EXPECT_EQ(r.gap, 0u);
  r = u.update(65535, 0xFFFFFFF0u);
  EXPECT_EQ(r.gap, 0u);
  r = u.update(2, 0x00000100u);  // 0 and 1 lost; both counters wrapped
  EXPECT_EQ(r.sequence, 65538u);
  EXPECT_EQ(r.gap, 2u);
  EXPECT_EQ(r.time_us, 0x100000100ull);
  r = u.update(2, 0x00000200u);  // a repeat is not a gap
  EXPECT_EQ(r.gap, 0u);
  r = u.update(0, 7);  // the glove rebooted: no 65000 lost frames, time does not go back
  EXPECT_TRUE(r.restarted);
  EXPECT_EQ(r.gap, 0u);
  EXPECT_EQ(r.sequence, 65539u);
  EXPECT_EQ(r.time_us, 0x100000200ull);
  r = u.update(1, 17);
  EXPECT_EQ(r.time_us, 0x100000200ull + 10);
  u.reset();
  r = u.update(10, 5);
  EXPECT_EQ(r.sequence, 10u);
  EXPECT_EQ(r.time_us, 5u);
}

TEST(LinkBudgetTest, FrameSizesAndRates) {
  EXPECT_EQ(data_frame_bytes(12), 281u);
  EXPECT_EQ(data_frame_bytes(5), 127u);
  EXPECT_NEAR(max_frame_rate_hz(12, 57600), 20.5, 0.1);
  EXPECT_NEAR(max_frame_rate_hz(12, 1000000), 355.9, 0.1);
}

}  // namespace
}  // namespace hapticd::glove

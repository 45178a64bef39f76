// The raw glove log, recording a driver's stream, and replaying it tick for tick.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "drivers/glove/replay/recording_glove.h"
#include "drivers/glove/replay/replay_glove.h"
#include "drivers/glove/serial/glove_wire.h"
#include "engine/core/error.h"
#include "tests/drivers/glove/glove_test_util.h"
#include "tests/support/alloc_counter.h"
#include "tests/support/files.h"

namespace hapticd::glove {
namespace {

using test::random_frame;
using test::same_frame;

std::filesystem::path temp_dir(const std::string& name) {
  const char* t = std::getenv("TMPDIR");
  auto d = std::filesystem::path(t ? t : "/tmp") / ("hapticd-replay-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// A glove that delivers a scripted stream: per read call, some frames; per call, a tracking state.
class ScriptedGlove final : public GloveDriver {
 public:
  struct Tick {
    std::vector<GloveFrame> frames;
    bool lost = false;
  };
  explicit ScriptedGlove(std::vector<Tick> ticks) : ticks_(std::move(ticks)) {}
  void start() override { started_ = true; }
  void stop() noexcept override { started_ = false; }
  int read(GloveFrame* out, int max_frames) noexcept override {
    if (k_ >= ticks_.size()) {
      lost_ = true;
      return 0;
    }
    const Tick& t = ticks_[k_++];
    lost_ = t.lost;
    int n = 0;
    for (const GloveFrame& f : t.frames)
      if (n < max_frames) out[n++] = f;
    return n;
  }
  GloveHealth health() const noexcept override {
    GloveHealth h;
    h.tracking_lost = lost_;
    return h;
  }
  std::string describe() const override { return "scripted"; }
  std::optional<SensorRanges> sensor_ranges() const override { return ranges; }
  std::optional<SensorRanges> ranges;  // what the scripted glove reports (nullopt: unknown)

 private:
  std::vector<Tick> ticks_;
  size_t k_ = 0;
  bool lost_ = false;
  bool started_ = false;
};

std::vector<ScriptedGlove::Tick> script(int n_ticks, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<ScriptedGlove::Tick> ticks(static_cast<size_t>(n_ticks));
  uint32_t seq = 0;
  for (int k = 0; k < n_ticks; ++k) {
    auto& t = ticks[static_cast<size_t>(k)];
    t.lost = (k >= 40 && k < 55);                            // a stretch of lost tracking
    const int n = t.lost ? 0 : static_cast<int>(rng() % 3);  // 0, 1 or 2 frames a tick
    for (int i = 0; i < n; ++i) {
      GloveFrame f = random_frame(rng, 12, seq, 10000ull * seq);
      f.host_time_ns = 1000000ll * k + i;
      ++seq;
      t.frames.push_back(f);
    }
  }
  return ticks;
}

TEST(GloveLogTest, RecordsRoundTripAndCsvHasOneRowPerSensor) {
  const auto dir = temp_dir("log");
  std::mt19937 rng(1);
  std::vector<GloveLogRecord> recs;
  for (int i = 0; i < 50; ++i) {
    GloveLogRecord r;
    r.tick = static_cast<uint64_t>(i);
    r.frame = random_frame(rng, i % 17, static_cast<uint32_t>(i) * 70000u, 1ull << 40);
    r.frame.host_time_ns = -5 + i;
    recs.push_back(r);
    if (i == 20) {
      GloveLogRecord t;
      t.kind = GloveLogKind::kTracking;
      t.tracking_lost = true;
      t.tick = 20;
      recs.push_back(t);
    }
  }
  {
    GloveLogWriter w(dir / "glove.raw", {1000.0, "serial:/dev/ttyUSB0@500000"});
    for (const auto& r : recs) w.write(r);
    w.close();
  }
  const GloveLog log = read_glove_log(dir / "glove.raw");
  EXPECT_EQ(log.header.loop_rate_hz, 1000.0);
  EXPECT_EQ(log.header.source, "serial:/dev/ttyUSB0@500000");
  ASSERT_EQ(log.records.size(), recs.size());
  size_t sensors = 0;
  for (size_t i = 0; i < recs.size(); ++i) {
    EXPECT_EQ(log.records[i].kind, recs[i].kind);
    EXPECT_EQ(log.records[i].tick, recs[i].tick);
    EXPECT_EQ(log.records[i].tracking_lost, recs[i].tracking_lost);
    if (recs[i].kind == GloveLogKind::kFrame) {
      EXPECT_TRUE(same_frame(log.records[i].frame, recs[i].frame)) << i;
      EXPECT_EQ(log.records[i].frame.host_time_ns, recs[i].frame.host_time_ns);
      sensors += recs[i].frame.sensor_count;
    }
  }
  write_glove_csv(log, dir / "glove.csv");
  std::ifstream csv(dir / "glove.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("tick,host_time_ns,glove_time_us,sequence,tracking_lost,sensor_id,status,acc_x", 0), 0u);
  size_t rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, sensors);

  // a log cut short keeps its whole records; garbage is an error naming the file
  std::filesystem::resize_file(dir / "glove.raw", std::filesystem::file_size(dir / "glove.raw") - 7);
  bool truncated = false;
  EXPECT_EQ(read_glove_log(dir / "glove.raw", &truncated).records.size(), recs.size() - 1);
  EXPECT_TRUE(truncated);
  std::ofstream(dir / "bad.raw")
      << "not a glove log at all, definitely not; padding padding padding padding padding padding";
  EXPECT_THROW(read_glove_log(dir / "bad.raw"), InputError);
  EXPECT_THROW(read_glove_log(dir / "missing.raw"), InputError);
}

// Hostile files: not a regular file, a header whose length field claims gigabytes, a record whose sensor
// count is out of range; each an InputError naming the file (and the byte), nothing big allocated.
TEST(GloveLogTest, HostileFilesAreRefusedNamingTheFile) {
  const auto dir = temp_dir("hostile");
  auto error_of = [](const std::filesystem::path& p) {
    try {
      read_glove_log(p);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of("/dev/zero"), "/dev/zero: glove log is a character device, not a regular file");
  EXPECT_EQ(error_of(dir), dir.string() + ": glove log is a directory, not a regular file");
  {
    GloveLogWriter w(dir / "ok.raw", {1000.0, "sim"});
    GloveLogRecord r;
    r.frame.sensor_count = 2;
    w.write(r);
    w.close();
  }
  const std::string bytes = hapticd::test::slurp(dir / "ok.raw");
  ASSERT_EQ(bytes.size(), kGloveLogHeaderBytes + kGloveLogRecordFixedBytes + 2 * GW_SENSOR_BYTES);
  std::string huge = bytes;
  huge[12] = huge[13] = huge[14] = huge[15] = '\xff';  // header bytes: 4 GiB
  std::ofstream(dir / "huge.raw", std::ios::binary) << huge;
  EXPECT_EQ(error_of(dir / "huge.raw"), (dir / "huge.raw").string() + ": bad glove log header size (4294967295 bytes)");
  std::string count = bytes;
  count[kGloveLogHeaderBytes + 2] = static_cast<char>(200);  // 200 sensors
  std::ofstream(dir / "count.raw", std::ios::binary) << count;
  EXPECT_EQ(error_of(dir / "count.raw"),
            (dir / "count.raw").string() + ": byte 100: not a glove log record (kind 1, 200 sensors)");
  // many records across read chunks decode as written
  {
    GloveLogWriter w(dir / "many.raw", {1000.0, "sim"});
    std::mt19937 rng(3);
    for (int i = 0; i < 5000; ++i) {
      GloveLogRecord r;
      r.tick = static_cast<uint64_t>(i);
      r.frame = random_frame(rng, i % 17, static_cast<uint32_t>(i), 1);
      w.write(r);
    }
    w.close();
  }
  const GloveLog many = read_glove_log(dir / "many.raw");
  ASSERT_EQ(many.records.size(), 5000u);
  EXPECT_EQ(many.records.back().tick, 4999u);
  EXPECT_EQ(many.records.back().frame.sensor_count, 4999 % 17);
}

// Record a scripted stream as the runner would use it (read, then health, once per tick), then replay
// it: every tick gives the same frames and the same tracking state.
TEST(ReplayGloveTest, ReplayReproducesTheRecordedStreamTickForTick) {
  const auto dir = temp_dir("replay");
  const auto ticks = script(200, 2);
  std::vector<std::vector<GloveFrame>> seen;
  std::vector<bool> lost;
  {
    RecordingGlove rec(std::make_unique<ScriptedGlove>(ticks), dir / "glove.raw", 1000.0, /*lossless=*/true);
    rec.start();
    GloveFrame buf[8];
    for (size_t k = 0; k < ticks.size() + 10; ++k) {  // 10 ticks past the script's end
      const int n = rec.read(buf, 8);
      seen.emplace_back(buf, buf + n);
      lost.push_back(rec.health().tracking_lost);
    }
    rec.stop();
    EXPECT_EQ(rec.records_dropped(), 0u);
    EXPECT_EQ(rec.error(), "");
    EXPECT_EQ(rec.describe(), "scripted");
  }
  ReplayGlove rep(dir / "glove.raw", 1000.0);
  EXPECT_EQ(rep.recorded_ticks(), ticks.size() + 10);
  rep.start();
  GloveFrame buf[8];
  uint64_t frames = 0;
  for (size_t k = 0; k < seen.size(); ++k) {
    const int n = rep.read(buf, 8);
    ASSERT_EQ(static_cast<size_t>(n), seen[k].size()) << "tick " << k;
    for (int i = 0; i < n; ++i) {
      EXPECT_TRUE(same_frame(buf[i], seen[k][static_cast<size_t>(i)])) << k;
      EXPECT_EQ(buf[i].host_time_ns, seen[k][static_cast<size_t>(i)].host_time_ns);
    }
    frames += static_cast<uint64_t>(n);
    EXPECT_EQ(rep.health().tracking_lost, lost[k]) << "tick " << k;
  }
  EXPECT_EQ(rep.health().frames_received, frames);
  EXPECT_EQ(rep.health().sensor_count, 12);
  // past the recording's end: no frames, tracking lost
  EXPECT_EQ(rep.read(buf, 8), 0);
  EXPECT_TRUE(rep.health().tracking_lost);
  EXPECT_FALSE(rep.health().connected);
}

// Version 2 records the ranges the recorded glove reported; a version 1 log (the same records after a
// 96-byte header) still replays, with the fixed ±2 g, ±250 °/s, ±1.3 Ga it was always decoded with.
TEST(ReplayGloveTest, Version2RecordsTheRangesAndVersion1StillReplays) {
  const auto dir = temp_dir("ranges");
  const auto ticks = script(60, 4);
  const SensorRanges glove_ranges{AccRange::k8g, GyroRange::k2000dps, MagGain::k4_7Ga};
  {
    auto g = std::make_unique<ScriptedGlove>(ticks);
    g->ranges = glove_ranges;
    RecordingGlove rec(std::move(g), dir / "glove.raw", 1000.0, /*lossless=*/true);
    rec.start();
    EXPECT_EQ(rec.sensor_ranges()->gyro, GyroRange::k2000dps);
    GloveFrame buf[8];
    for (size_t k = 0; k < ticks.size(); ++k) rec.read(buf, 8);
    rec.stop();
  }
  const GloveLog v2 = read_glove_log(dir / "glove.raw");
  EXPECT_EQ(v2.version, 2u);
  ASSERT_TRUE(v2.ranges);
  EXPECT_EQ(v2.ranges->acc, AccRange::k8g);
  EXPECT_EQ(v2.ranges->gyro, GyroRange::k2000dps);
  EXPECT_EQ(v2.ranges->mag, MagGain::k4_7Ga);
  ReplayGlove rep2(dir / "glove.raw", 1000.0);
  ASSERT_TRUE(rep2.sensor_ranges());
  EXPECT_EQ(rep2.sensor_ranges()->gyro, GyroRange::k2000dps);

  // the same log as version 1 wrote it: version 1, header 96 bytes, no range bytes
  std::string bytes = hapticd::test::slurp(dir / "glove.raw");
  bytes.erase(kGloveLogHeaderBytesV1, kGloveLogHeaderBytes - kGloveLogHeaderBytesV1);
  bytes[8] = 1;
  bytes[12] = static_cast<char>(kGloveLogHeaderBytesV1);
  std::ofstream(dir / "v1.raw", std::ios::binary) << bytes;
  const GloveLog v1 = read_glove_log(dir / "v1.raw");
  EXPECT_EQ(v1.version, 1u);
  EXPECT_FALSE(v1.ranges);
  ASSERT_EQ(v1.records.size(), v2.records.size());
  for (size_t i = 0; i < v1.records.size(); ++i) EXPECT_TRUE(same_frame(v1.records[i].frame, v2.records[i].frame));
  ReplayGlove rep1(dir / "v1.raw", 1000.0);
  ASSERT_TRUE(rep1.sensor_ranges());
  EXPECT_EQ(rep1.sensor_ranges()->acc, AccRange::k2g);
  EXPECT_EQ(rep1.sensor_ranges()->gyro, GyroRange::k250dps);
  EXPECT_EQ(rep1.sensor_ranges()->mag, MagGain::k1_3Ga);

  // a driver that does not know its ranges: version 2 without them, replayed like version 1
  {
    RecordingGlove rec(std::make_unique<ScriptedGlove>(ticks), dir / "unknown.raw", 1000.0, true);
    rec.start();
    rec.stop();
  }
  EXPECT_FALSE(read_glove_log(dir / "unknown.raw").ranges);
  // impossible range codes are refused, naming the file
  std::string bad = hapticd::test::slurp(dir / "glove.raw");
  bad[kGloveLogHeaderBytesV1 + 1] = 9;
  std::ofstream(dir / "bad.raw", std::ios::binary) << bad;
  try {
    read_glove_log(dir / "bad.raw");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.raw: glove log header: impossible range codes 2, 9, 5"),
              std::string::npos)
        << e.what();
  }
}

TEST(ReplayGloveTest, AtTwiceTheRecordedRateFramesComeEveryOtherTick) {
  const auto dir = temp_dir("rate");
  std::vector<ScriptedGlove::Tick> ticks(10);
  std::mt19937 rng(3);
  for (uint32_t k = 0; k < 10; ++k) ticks[k].frames.push_back(random_frame(rng, 5, k, k));
  {
    RecordingGlove rec(std::make_unique<ScriptedGlove>(ticks), dir / "glove.raw", 500.0, true);
    rec.start();
    GloveFrame buf[8];
    for (int k = 0; k < 10; ++k) rec.read(buf, 8);
    rec.stop();
  }
  ReplayGlove rep(dir / "glove.raw", 1000.0);
  rep.start();
  GloveFrame buf[8];
  for (uint32_t k = 0; k < 20; ++k) {
    const int n = rep.read(buf, 8);
    if (k % 2 == 0) {
      ASSERT_EQ(n, 1) << k;
      EXPECT_EQ(buf[0].sequence, k / 2);
    } else {
      EXPECT_EQ(n, 0) << k;
    }
  }
}

TEST(ReplayGloveTest, RepeatStartsTheLogAgainAtItsEnd) {
  const auto dir = temp_dir("repeat");
  std::vector<ScriptedGlove::Tick> ticks(10);
  std::mt19937 rng(6);
  for (uint32_t k = 0; k < 10; ++k) ticks[k].frames.push_back(random_frame(rng, 5, k, k));
  {
    RecordingGlove rec(std::make_unique<ScriptedGlove>(ticks), dir / "glove.raw", 1000.0, true);
    rec.start();
    GloveFrame buf[8];
    for (int k = 0; k < 10; ++k) rec.read(buf, 8);
    rec.stop();
  }
  ReplayGlove rep(dir / "glove.raw", 1000.0, /*repeat=*/true);
  rep.start();
  GloveFrame buf[8];
  for (uint32_t k = 0; k < 25; ++k) {
    ASSERT_EQ(rep.read(buf, 8), 1) << k;
    EXPECT_EQ(buf[0].sequence, k % 10);
    EXPECT_FALSE(rep.health().tracking_lost);
  }
}

// ISSUE15 row 17: a frame record whose flags bit 0 (tracking lost) is set makes its tick lost, like a
// tracking-change record; the frames are still delivered. Ticks without a flagged frame are not lost.
TEST(ReplayGloveTest, FramesFlaggedLostMakeTheirTickLost) {
  const auto dir = temp_dir("frame-lost");
  std::mt19937 rng(8);
  std::vector<bool> flagged(30);
  {
    GloveLogWriter w(dir / "glove.raw", {1000.0, "crafted"});
    for (uint32_t k = 0; k < 30; ++k) {
      GloveLogRecord r;
      r.tick = k;
      r.frame = random_frame(rng, 4, k, 1000ull * k);
      flagged[k] = (k >= 10 && k < 20) || k == 25;
      r.tracking_lost = flagged[k];
      w.write(r);
    }
    GloveLogRecord end;
    end.kind = GloveLogKind::kEnd;
    end.tick = 30;
    w.write(end);
    w.close();
  }
  ReplayGlove rep(dir / "glove.raw", 1000.0);
  rep.start();
  GloveFrame buf[8];
  int lost = 0;
  for (uint32_t k = 0; k < 30; ++k) {
    ASSERT_EQ(rep.read(buf, 8), 1) << k;
    EXPECT_EQ(buf[0].sequence, k);
    EXPECT_EQ(rep.health().tracking_lost, flagged[k]) << "tick " << k;
    lost += rep.health().tracking_lost ? 1 : 0;
  }
  EXPECT_EQ(lost, 11);
}

TEST(ReplayGloveTest, ReadAndHealthAllocateNothing) {
  const auto dir = temp_dir("alloc");
  const auto ticks = script(100, 4);
  RecordingGlove rec(std::make_unique<ScriptedGlove>(ticks), dir / "glove.raw", 1000.0, true);
  rec.start();
  GloveFrame buf[8];
  {
    hapticd::test::AllocCounter c;
    for (int k = 0; k < 100; ++k) {
      rec.read(buf, 8);
      (void)rec.health();
    }
    EXPECT_EQ(c.allocations(), 0u);
  }
  rec.stop();
  ReplayGlove rep(dir / "glove.raw", 1000.0);
  rep.start();
  hapticd::test::AllocCounter c;
  for (int k = 0; k < 100; ++k) {
    rep.read(buf, 8);
    (void)rep.health();
  }
  EXPECT_EQ(c.allocations(), 0u);
}

TEST(ReplayGloveTest, RecordingIntoAnUnwritablePlaceFailsBeforeStarting) {
  const auto ticks = script(5, 5);
  RecordingGlove rec(std::make_unique<ScriptedGlove>(ticks), "/proc/hapticd-no/glove.raw", 1000.0, true);
  EXPECT_ANY_THROW(rec.start());
}

}  // namespace
}  // namespace hapticd::glove

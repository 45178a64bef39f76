// The glove driver contract (engine/core/glove_driver.h, drivers/glove/README.md), one typed suite run
// against every glove driver: the simulated glove, the serial glove through a pseudo-terminal (the
// pty glove plays the Arduino) and the replay of a recorded log. A harness per driver supplies frames;
// flags say which parts of the contract a driver takes part in (a replay cannot be "behind").
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "drivers/glove/replay/glove_log.h"
#include "drivers/glove/replay/replay_glove.h"
#include "drivers/glove/serial/serial_glove.h"
#include "drivers/glove/sim/sim_glove.h"
#include "engine/hand/hand_model.h"
#include "tests/drivers/glove/glove_test_util.h"
#include "tests/drivers/glove/pty_glove.h"
#include "tests/support/alloc_counter.h"
#include "tests/support/wait_for.h"

namespace hapticd::glove {
namespace {

using hapticd::test::wait_for;

std::string temp_path(const std::string& name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir ? dir : "/tmp") + "/hapticd-conf-" + std::to_string(::getpid()) + "-" + name;
}

// ---- harnesses: driver() is not started; supply(n) makes n new frames readable (kBatches drivers)

struct SimHarness {
  static constexpr const char* kKind = "sim:";
  static constexpr bool kBatches = true;         // supply(n) → exactly n new frames
  static constexpr bool kLosesTracking = false;  // a simulation never loses the hand
  static constexpr double kRate_Hz = 1000.0;
  double t_s = -0.5 / kRate_Hz;  // sample k is due at k / rate: nothing before the first supply
  std::unique_ptr<sim::SimGlove> glove;
  SimHarness() {
    sim::SimGloveOptions o;
    o.motion = "still";
    o.rate_Hz = kRate_Hz;
    glove = std::make_unique<sim::SimGlove>(hand::make_hand_model(hand::HandParams{}), o);
    glove->set_clock([this] { return t_s; });
  }
  GloveDriver& driver() { return *glove; }
  void supply(int n) { t_s += n / kRate_Hz; }
  void end_stream() {}
};

struct SerialHarness {
  static constexpr const char* kKind = "serial:";
  static constexpr bool kBatches = true;
  static constexpr bool kLosesTracking = true;  // silence longer than the timeout, or unplugged
  test::PtyGlove fake{temp_path("ttyGLOVE")};
  std::unique_ptr<SerialGlove> glove;
  std::mt19937 rng{3};
  uint32_t sent = 0;
  SerialHarness() {
    SerialGloveParams p;
    p.path = fake.link();
    p.baud = 1000000;
    p.ring_frames = 256;
    p.tracking_timeout_s = 0.2;
    glove = std::make_unique<SerialGlove>(p);
  }
  GloveDriver& driver() { return *glove; }
  void supply(int n) {
    for (int i = 0; i < n; ++i, ++sent) fake.send_frame(test::random_frame(rng, 12, sent, 1000u * sent));
    EXPECT_TRUE(wait_for([&] { return glove->health().frames_received >= sent; })) << "the pty glove's frames";
  }
  void end_stream() {  // the glove goes silent
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
};

struct ReplayHarness {
  static constexpr const char* kKind = "replay:";
  static constexpr bool kBatches = false;       // read call k returns recorded tick k's frames
  static constexpr bool kLosesTracking = true;  // past the log's end
  static constexpr uint64_t kTicks = 200;
  std::filesystem::path file = temp_path("glove.raw");
  std::unique_ptr<ReplayGlove> glove;
  ReplayHarness() {
    {
      GloveLogWriter w(file, GloveLogHeader{1000.0, "conformance"});
      std::mt19937 rng(5);
      for (uint64_t k = 0; k < kTicks; ++k) {
        GloveLogRecord r;
        r.tick = k;
        r.frame = test::random_frame(rng, 12, static_cast<uint32_t>(k), 1000u * k);
        w.write(r);
      }
      GloveLogRecord end;
      end.kind = GloveLogKind::kEnd;
      end.tick = kTicks;
      w.write(end);
      w.close();
    }
    glove = std::make_unique<ReplayGlove>(file, 1000.0);
  }
  ~ReplayHarness() { std::filesystem::remove(file); }
  GloveDriver& driver() { return *glove; }
  void supply(int) {}
  void end_stream() {
    GloveFrame f;
    for (uint64_t k = 0; k <= kTicks; ++k) (void)glove->read(&f, 1);
  }
};

template <class H>
class GloveConformance : public ::testing::Test {
 protected:
  H harness;
  GloveDriver& g() { return harness.driver(); }
  // Reads until n frames arrived or the deadline, at most chunk per read (kBatches: supplied a chunk at
  // a time, so that none is older than the newest chunk and dropped).
  std::vector<GloveFrame> take(size_t n, int chunk) {
    std::vector<GloveFrame> got;
    std::vector<GloveFrame> buf(static_cast<size_t>(chunk));
    size_t supplied = 0;
    wait_for([&] {
      if (H::kBatches && supplied <= got.size()) {
        harness.supply(chunk);
        supplied += static_cast<size_t>(chunk);
      }
      const int k = g().read(buf.data(), chunk);
      EXPECT_GE(k, 0);
      EXPECT_LE(k, chunk);
      got.insert(got.end(), buf.begin(), buf.begin() + std::max(k, 0));
      return got.size() >= n;
    });
    return got;
  }
};

using Gloves = ::testing::Types<SimHarness, SerialHarness, ReplayHarness>;
TYPED_TEST_SUITE(GloveConformance, Gloves);

TYPED_TEST(GloveConformance, DescribeNamesTheKind) {
  EXPECT_EQ(this->g().describe().rfind(TypeParam::kKind, 0), 0u) << this->g().describe();
}

TYPED_TEST(GloveConformance, ConnectedBetweenStartAndStop) {
  EXPECT_FALSE(this->g().health().connected);
  this->g().start();
  EXPECT_TRUE(wait_for([&] { return this->g().health().connected; }));
  this->g().stop();
  EXPECT_FALSE(this->g().health().connected);
  this->g().stop();  // twice is harmless
}

TYPED_TEST(GloveConformance, ReadReturnsAtMostTheAskedCount) {
  this->g().start();
  GloveFrame buf[4];
  EXPECT_EQ(this->g().read(buf, 0), 0);
  const std::vector<GloveFrame> got = this->take(12, 3);  // checks 0 ≤ read ≤ 3 on every call
  EXPECT_GE(got.size(), 12u);
  this->g().stop();
}

TYPED_TEST(GloveConformance, FramesArriveOldestFirst) {
  this->g().start();
  const std::vector<GloveFrame> got = this->take(40, 4);
  ASSERT_GE(got.size(), 40u);
  for (size_t i = 1; i < got.size(); ++i) {
    EXPECT_EQ(got[i].sequence, got[i - 1].sequence + 1) << i;
    EXPECT_GE(got[i].glove_time_us, got[i - 1].glove_time_us) << i;
  }
  this->g().stop();
}

TYPED_TEST(GloveConformance, HealthAccountsTheFramesTaken) {
  this->g().start();
  const std::vector<GloveFrame> got = this->take(10, 8);
  ASSERT_FALSE(got.empty());
  const GloveHealth h = this->g().health();
  EXPECT_GE(h.frames_received, got.size());
  EXPECT_EQ(h.sensor_count, got.back().sensor_count);
  for (int i = 0; i < got.back().sensor_count; ++i)
    EXPECT_NE(h.sensors_seen_mask & (1u << got.back().sensors[static_cast<size_t>(i)].sensor_id), 0u) << i;
  EXPECT_FALSE(h.tracking_lost) << "frames are flowing";
  this->g().stop();
}

// Behind by more than max: the newest max frames, then nothing older later (dropped, counted).
TYPED_TEST(GloveConformance, BehindTakesTheNewestAndCountsTheRest) {
  if (!TypeParam::kBatches) GTEST_SKIP() << "a replay is never behind: it plays tick by tick";
  this->g().start();
  this->harness.supply(10);
  GloveFrame buf[10];
  ASSERT_EQ(this->g().read(buf, 3), 3);
  EXPECT_EQ(buf[1].sequence, buf[0].sequence + 1);
  EXPECT_EQ(buf[2].sequence, buf[1].sequence + 1);
  EXPECT_EQ(this->g().read(buf, 10), 0) << "nothing new since the last call";
  EXPECT_GE(this->g().health().frames_overrun, 7u);
  this->g().stop();
}

TYPED_TEST(GloveConformance, TrackingLostWhenTheStreamEnds) {
  this->g().set_tracking_timeout(0.1);
  this->g().start();
  (void)this->take(5, 8);
  EXPECT_FALSE(this->g().health().tracking_lost);
  this->harness.end_stream();
  GloveFrame f;
  (void)this->g().read(&f, 1);
  EXPECT_EQ(this->g().health().tracking_lost, TypeParam::kLosesTracking);
  this->g().stop();
}

TYPED_TEST(GloveConformance, ReadAndHealthAllocateNothing) {
  this->g().start();
  (void)this->take(4, 8);
  if (TypeParam::kBatches) this->harness.supply(20);
  GloveFrame buf[8];
  int n = 0;
  {
    hapticd::test::AllocCounter counter;
    for (int i = 0; i < 50; ++i) {
      n += this->g().read(buf, 8);
      (void)this->g().health();
    }
    EXPECT_EQ(counter.allocations(), 0u);
  }
  EXPECT_GT(n, 0);
  this->g().stop();
}

}  // namespace
}  // namespace hapticd::glove

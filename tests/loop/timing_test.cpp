#include "engine/loop/timing.h"

#include <gtest/gtest.h>

#include "engine/loop/watchdog.h"

namespace hapticd::loop {
namespace {

TEST(TimingHistogram, MeanPercentilesMax) {
  TimingHistogram h(0.1, 1000.0);
  for (int i = 1; i <= 100; ++i) h.add(static_cast<double>(i));  // 1..100 µs
  EXPECT_EQ(h.count(), 100u);
  EXPECT_DOUBLE_EQ(h.mean_us(), 50.5);
  EXPECT_DOUBLE_EQ(h.max_us(), 100.0);
  EXPECT_DOUBLE_EQ(h.min_us(), 1.0);
  EXPECT_NEAR(h.percentile_us(0.99), 99.0, 0.11);
  EXPECT_NEAR(h.percentile_us(0.5), 50.0, 0.11);
}

TEST(TimingHistogram, OverflowKeepsExactMax) {
  TimingHistogram h(1.0, 100.0);
  for (int i = 0; i < 98; ++i) h.add(10.0);
  h.add(5000.0);
  h.add(7000.0);
  EXPECT_DOUBLE_EQ(h.max_us(), 7000.0);
  EXPECT_DOUBLE_EQ(h.percentile_us(1.0), 7000.0);
  EXPECT_NEAR(h.percentile_us(0.5), 11.0, 1e-9);
  h.reset();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.percentile_us(0.99), 0.0);
}

// The latch policy trips once; the recover policy: tests/loop/watchdog_test.cpp.
TEST(Watchdog, LatchPolicyTripsOnceAfterConsecutiveMisses) {
  Watchdog w({.misses = 3, .policy = WatchdogPolicy::kLatch}, 1000.0);
  using E = Watchdog::Event;
  EXPECT_EQ(w.update(true, 0), E::kNone);
  EXPECT_EQ(w.update(true, 1), E::kNone);
  EXPECT_EQ(w.update(false, 2), E::kNone) << "a good tick resets the streak";
  EXPECT_EQ(w.update(true, 3), E::kNone);
  EXPECT_EQ(w.update(true, 4), E::kNone);
  EXPECT_EQ(w.update(true, 5), E::kLatched);
  EXPECT_EQ(w.update(true, 6), E::kNone) << "trips only once";
  EXPECT_TRUE(w.latched());
  EXPECT_EQ(w.trip_ticks()[0], 5u);
  EXPECT_EQ(w.misses(), 6u);
  EXPECT_EQ(w.longest_streak(), 4u);
}

}  // namespace
}  // namespace hapticd::loop

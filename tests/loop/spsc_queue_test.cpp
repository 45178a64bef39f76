#include "engine/loop/spsc_queue.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <thread>

#include "engine/loop/command.h"

namespace hapticd::loop {
namespace {

TEST(SpscQueue, RoundsCapacityUpToPowerOfTwo) {
  EXPECT_EQ(SpscQueue<int>(1).capacity(), 2u);
  EXPECT_EQ(SpscQueue<int>(5).capacity(), 8u);
  EXPECT_EQ(SpscQueue<int>(64).capacity(), 64u);
}

TEST(SpscQueue, FifoFullAndEmpty) {
  SpscQueue<int> q(4);
  int v = -1;
  EXPECT_FALSE(q.try_pop(v));
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.try_push(i));
  EXPECT_FALSE(q.try_push(99)) << "a full queue refuses";
  EXPECT_EQ(q.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(q.try_pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(q.try_pop(v));
  // wraps around many times
  for (int i = 0; i < 1000; ++i) {
    ASSERT_TRUE(q.try_push(i));
    ASSERT_TRUE(q.try_pop(v));
    ASSERT_EQ(v, i);
  }
  EXPECT_TRUE(q.empty());
}

TEST(SpscQueue, CarriesCommands) {
  CommandQueue q(8);
  Command c;
  c.type = CommandType::kObjectPose;
  c.target = 3;
  c.p_W = {0.1, 0.2, 0.3};
  ASSERT_TRUE(q.try_push(c));
  Command out;
  ASSERT_TRUE(q.try_pop(out));
  EXPECT_EQ(out.type, CommandType::kObjectPose);
  EXPECT_EQ(out.target, 3u);
  EXPECT_EQ(out.p_W[2], 0.3);
}

// Two threads, a small queue (many full/empty transitions): every item arrives once, in order.
TEST(SpscQueue, TwoThreadsDeliverEverythingInOrder) {
  constexpr std::uint64_t kItems = 2'000'000;
  SpscQueue<std::uint64_t> q(16);
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kItems;) {
      if (q.try_push(i)) ++i;
      else std::this_thread::yield();
    }
  });
  std::uint64_t expected = 0, v = 0, sum = 0;
  bool in_order = true;
  while (expected < kItems) {
    if (q.try_pop(v)) {
      in_order = in_order && v == expected;
      sum += v;
      ++expected;
    } else {
      std::this_thread::yield();
    }
  }
  producer.join();
  EXPECT_TRUE(in_order);
  EXPECT_EQ(sum, kItems * (kItems - 1) / 2);
  EXPECT_TRUE(q.empty());
}

}  // namespace
}  // namespace hapticd::loop

#include "engine/core/spsc_ring.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <thread>

#include "tests/support/alloc_counter.h"

namespace hapticd {
namespace {

TEST(SpscRing, RoundsCapacityUpToPowerOfTwo) {
  EXPECT_EQ(SpscRing<int>(1).capacity(), 2u);
  EXPECT_EQ(SpscRing<int>(5).capacity(), 8u);
  EXPECT_EQ(SpscRing<int>(64).capacity(), 64u);
  EXPECT_EQ(SpscRing<double>(16, 7).width(), 7u);
}

TEST(SpscRing, FifoFullAndEmpty) {
  SpscRing<int> q(4);
  int v = -1;
  EXPECT_FALSE(q.try_pop(v));
  EXPECT_EQ(q.front(), nullptr);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.try_push(i));
  EXPECT_FALSE(q.try_push(99)) << "a full ring refuses";
  EXPECT_EQ(q.try_begin_push(), nullptr);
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

struct Item {
  std::uint32_t id = 0;
  std::array<double, 3> p{};
};

TEST(SpscRing, CarriesStructsWithoutAllocating) {
  SpscRing<Item> q(8);
  Item out;
  test::AllocCounter alloc;
  for (std::uint32_t i = 0; i < 100; ++i) {
    ASSERT_TRUE(q.try_push(Item{i, {0.1 * i, 0.2, 0.3}}));
    ASSERT_TRUE(q.try_pop(out));
    ASSERT_EQ(out.id, i);
  }
  EXPECT_EQ(alloc.allocations(), 0u);
  EXPECT_EQ(out.p[0], 0.1 * 99);
}

// A slot of `width` values filled in place (the recorder's rows).
TEST(SpscRing, RowsFilledInPlace) {
  SpscRing<double> rows(2, 3);
  for (int r = 0; r < 2; ++r) {
    double* row = rows.try_begin_push();
    ASSERT_NE(row, nullptr);
    for (int c = 0; c < 3; ++c) row[c] = 10.0 * r + c;
    rows.commit_push();
  }
  EXPECT_EQ(rows.try_begin_push(), nullptr);
  for (int r = 0; r < 2; ++r) {
    const double* row = rows.front();
    ASSERT_NE(row, nullptr);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(row[c], 10.0 * r + c);
    rows.pop();
  }
  EXPECT_EQ(rows.front(), nullptr);
}

// Two threads, a small ring (many full/empty transitions): every item arrives once, in order.
TEST(SpscRing, TwoThreadsDeliverEverythingInOrder) {
#if defined(__SANITIZE_THREAD__)
  // TSan turns every atomic access into a call: a million items took 404 s there; 20 000 still wrap
  // the 16-slot ring over a thousand times (the hand-offs TSan checks).
  constexpr std::uint64_t kItems = 20'000;
#else
  constexpr std::uint64_t kItems = 1'000'000;
#endif
  SpscRing<std::uint64_t> q(16);
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kItems;) {
      if (q.try_push(i))
        ++i;
      else
        std::this_thread::yield();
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
}  // namespace hapticd

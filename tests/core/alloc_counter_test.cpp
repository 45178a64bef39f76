#include "tests/support/alloc_counter.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

namespace hapticd::test {
namespace {

TEST(AllocCounter, CountsAllocationsInsideTheGuardOnly) {
  auto before = std::make_unique<int>(1);  // outside any guard: not counted
  AllocCounter counter;
  EXPECT_EQ(counter.allocations(), 0u);
  std::vector<double> v(100);
  auto p = std::make_unique<int>(2);
  EXPECT_EQ(counter.allocations(), 2u);
  (void)before;
}

TEST(AllocCounter, StackWorkIsNotCounted) {
  AllocCounter counter;
  double acc = 0;
  for (int i = 0; i < 1000; ++i) acc += i * 0.5;
  EXPECT_GT(acc, 0.0);
  EXPECT_EQ(counter.allocations(), 0u);
}

}  // namespace
}  // namespace hapticd::test

#include "tests/support/alloc_counter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <new>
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

// std::stable_sort takes its buffer through the nothrow operator new: a hot path that sorted would hide
// from a counter that replaced only the throwing forms.
TEST(AllocCounter, CountsTheNothrowFormsToo) {
  std::vector<int> v(1000);
  for (int i = 0; i < 1000; ++i) v[static_cast<std::size_t>(i)] = (i * 7919) % 1000;
  AllocCounter counter;
  int* p = new (std::nothrow) int(3);
  EXPECT_EQ(counter.allocations(), 1u);
  delete p;
  std::stable_sort(v.begin(), v.end());
  EXPECT_GE(counter.allocations(), 2u);
  EXPECT_TRUE(std::is_sorted(v.begin(), v.end()));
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

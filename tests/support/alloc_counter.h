// Counts heap allocations made by this thread while a guard is alive. Linking hapticd_test_alloc
// replaces the global operator new/delete; use it to prove a hot path allocates nothing:
//   hapticd::test::AllocCounter counter;
//   run_ticks(1000);
//   EXPECT_EQ(counter.allocations(), 0u);
#pragma once

#include <cstdint>

namespace hapticd::test {

class AllocCounter {
 public:
  AllocCounter();
  ~AllocCounter();
  AllocCounter(const AllocCounter&) = delete;
  AllocCounter& operator=(const AllocCounter&) = delete;
  uint64_t allocations() const;

 private:
  uint64_t start_;
};

}  // namespace hapticd::test

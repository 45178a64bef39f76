// Counts heap allocations made by this thread while a guard is alive. Linking hapticd_test_alloc
// replaces the global operator new/delete; use it to prove a hot path allocates nothing:
//   hapticd::test::AllocCounter counter;
//   run_ticks(1000);
//   EXPECT_EQ(counter.allocations(), 0u);
// Under the sanitizer builds (HAPTICD_SANITIZE, gcc) the replacement stays: the runtimes are shared
// libraries, so this operator new wins over theirs, and its malloc/free are still ASan's and TSan's
// (heap overflows, use after free and races on the heap are caught; only ASan's new/delete mismatch
// checks are lost in the tests that link it). The count is the same as in Release: instrumentation adds
// no operator new calls, and alloc_counter_test's positive control runs there too.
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

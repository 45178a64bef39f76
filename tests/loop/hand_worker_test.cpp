// The two-hand tick's worker (hand_worker.h): every offered job runs exactly once, on the worker or taken
// back by the loop thread; what the loop thread wrote before offering is what the job reads, and what the
// job wrote is what the loop thread reads after finish(); outside a run the worker sleeps and the loop
// thread runs every job itself. Labelled tsan: the hand-off's ordering is what TSan checks here.
#include "engine/loop/hand_worker.h"
#include "engine/loop/runner.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <thread>

namespace hapticd::loop {
namespace {

// A job's context: an input the loop thread writes before offering, the output the job writes.
struct Payload {
  std::array<std::uint64_t, 64> in{};
  std::array<std::uint64_t, 64> out{};
  std::uint64_t runs = 0;
  static void job(void* self) noexcept {
    auto& p = *static_cast<Payload*>(self);
    for (std::size_t i = 0; i < p.in.size(); ++i) p.out[i] = p.in[i] * 3 + 1;
    ++p.runs;
  }
};

TEST(HandWorker, EveryJobRunsOnceAndItsInputsAndOutputsCrossTheHandOff) {
  HandWorker w;
  w.begin_run();
  Payload p;
  constexpr std::uint64_t kJobs = 20000;
  std::uint64_t mismatches = 0;
  for (std::uint64_t k = 0; k < kJobs; ++k) {
    for (std::size_t i = 0; i < p.in.size(); ++i) p.in[i] = k + i;
    w.offer(&Payload::job, &p);
    if (k % 3 == 0) std::this_thread::yield();  // sometimes the worker gets there first, sometimes not
    w.finish();
    for (std::size_t i = 0; i < p.out.size(); ++i) mismatches += p.out[i] != (k + i) * 3 + 1;
  }
  w.end_run();
  EXPECT_EQ(mismatches, 0u);
  EXPECT_EQ(p.runs, kJobs);
  EXPECT_EQ(w.jobs_on_worker() + w.jobs_taken_back(), kJobs);
  if (loop::usable_cpus() >= 2) {
    EXPECT_GT(w.jobs_on_worker(), 0u);  // the worker really ran some
  }
}

TEST(HandWorker, OutsideARunTheLoopThreadRunsEveryJobItself) {
  HandWorker w;  // never begun: asleep
  Payload p;
  for (int k = 0; k < 100; ++k) {
    w.offer(&Payload::job, &p);
    std::this_thread::yield();
    w.finish();
  }
  EXPECT_EQ(p.runs, 100u);
  EXPECT_EQ(w.jobs_on_worker(), 0u);
  EXPECT_EQ(w.jobs_taken_back(), 100u);
  // and a run after that hands jobs over again
  w.begin_run();
  for (int k = 0; k < 2000; ++k) {
    w.offer(&Payload::job, &p);
    w.finish();
  }
  w.end_run();
  EXPECT_EQ(p.runs, 2100u);
  EXPECT_EQ(w.jobs_on_worker() + w.jobs_taken_back(), 2100u);
}

}  // namespace
}  // namespace hapticd::loop

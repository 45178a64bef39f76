#include "engine/loop/hand_worker.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace hapticd::loop {

namespace {
void cpu_relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}
// spins between yields of the time slice (a few microseconds of pauses): other threads of the run (the
// recorder's writer, DDS, a preempted worker mid-job) get the core when they need it, the hand-off stays
// fast when not
constexpr int kSpinsPerYield = 4096;

// Both threads' wait: a pause per call, a yield every kSpinsPerYield calls.
class Backoff {
 public:
  void pause() noexcept {
    cpu_relax();
    if (++spins_ == kSpinsPerYield) {
      spins_ = 0;
      std::this_thread::yield();
    }
  }
  void reset() noexcept { spins_ = 0; }

 private:
  int spins_ = 0;
};
}  // namespace

HandWorker::HandWorker() : thread_([this] { work(); }) {}

HandWorker::~HandWorker() {
  stop_.store(true, std::memory_order_relaxed);
  begin_run();  // wakes it to see stop_
  thread_.join();
}

void HandWorker::begin_run() noexcept {
  running_.store(true, std::memory_order_release);
  running_.notify_one();
}

void HandWorker::end_run() noexcept { running_.store(false, std::memory_order_release); }

bool HandWorker::claim(std::uint64_t generation) noexcept {
  std::uint64_t expected = generation - 1;
  return claimed_.compare_exchange_strong(expected, generation, std::memory_order_acq_rel);
}

void HandWorker::offer(Job job, void* context) noexcept {
  job_ = job;
  context_ = context;
  offered_.store(offered_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
}

void HandWorker::finish() noexcept {
  const std::uint64_t g = offered_.load(std::memory_order_relaxed);
  if (claim(g)) {  // the worker has not started it: run it here
    job_(context_);
    ++taken_back_;
    return;
  }
  Backoff backoff;  // the worker has it: wait for its done
  while (done_.load(std::memory_order_acquire) != g) backoff.pause();
}

void HandWorker::work() noexcept {
  std::uint64_t seen = 0;
  Backoff backoff;
  while (!stop_.load(std::memory_order_relaxed)) {
    if (!running_.load(std::memory_order_acquire)) {
      running_.wait(false, std::memory_order_acquire);  // asleep between runs
      continue;
    }
    const std::uint64_t g = offered_.load(std::memory_order_acquire);
    if (g != seen) {
      seen = g;
      // a claim for an older generation than the newest fails: the loop thread took that one back
      if (claim(g)) {
        job_(context_);
        on_worker_.fetch_add(1, std::memory_order_relaxed);
        done_.store(g, std::memory_order_release);
      }
      backoff.reset();
      continue;
    }
    backoff.pause();
  }
}

}  // namespace hapticd::loop

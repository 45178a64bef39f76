// A second thread for a two-hand tick: while the loop thread reads the first hand's glove and runs its
// sense half, the worker runs the second hand's, and the same for the proxies stage (engine/loop/README.md
// "Two hands"). Those parts of the two hands share nothing they write (each has its own Model, Data and
// drivers; the proxies only read the shared world), so the results are the same numbers whichever thread
// runs a job.
//
// The hand-off takes no lock and makes no system call on the loop thread: the loop thread offers a job
// (a generation counter, release), the worker claims it (a compare-and-swap on the same generation) and
// says when it is done (release). When the loop thread is through with its own hand and the worker has
// not claimed the job yet (it was preempted, or the machine has one free core too few), the loop thread
// claims it and runs it itself: a tick is never slower than the serial one by more than the hand-off.
// During a run (between begin_run and end_run) the worker waits by spinning (with a pause, and a yield of
// its time slice every few thousand spins), so it keeps one core busy for the run: the price of a
// hand-off within a microsecond. Between runs it sleeps.
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>

namespace hapticd::loop {

class HandWorker {
 public:
  using Job = void (*)(void* context) noexcept;

  HandWorker();  // starts the thread, asleep (off the real-time path, like begin_run and end_run)
  ~HandWorker();

  // Before and after a run's ticks: the worker spins between them and sleeps outside them.
  void begin_run() noexcept;
  void end_run() noexcept;
  HandWorker(const HandWorker&) = delete;
  HandWorker& operator=(const HandWorker&) = delete;

  // Loop thread. Offers job(context) to the worker and returns at once. One job at a time: every offer
  // is followed by finish() before the next.
  void offer(Job job, void* context) noexcept;
  // Loop thread. Returns when the offered job has run, on the worker or, when the worker had not
  // claimed it, here. Its effects are visible to the caller afterwards.
  void finish() noexcept;

  // Jobs the worker ran and jobs the loop thread took back (for tests and the run's figures).
  std::uint64_t jobs_on_worker() const noexcept { return on_worker_.load(std::memory_order_relaxed); }
  std::uint64_t jobs_taken_back() const noexcept { return taken_back_; }

 private:
  void work() noexcept;
  bool claim(std::uint64_t generation) noexcept;

  // written by offer() before offered_ is released, read by the claimer after
  Job job_ = nullptr;
  void* context_ = nullptr;
  std::atomic<std::uint64_t> offered_{0};  // generation of the newest job
  std::atomic<std::uint64_t> claimed_{0};  // generation of the newest claimed job
  std::atomic<std::uint64_t> done_{0};     // generation of the newest job the worker finished
  std::atomic<std::uint64_t> on_worker_{0};
  std::atomic<bool> running_{false};  // between begin_run and end_run (or stopping)
  std::atomic<bool> stop_{false};
  std::uint64_t taken_back_ = 0;  // loop thread only
  std::thread thread_;            // last: starts after the members it reads exist
};

}  // namespace hapticd::loop

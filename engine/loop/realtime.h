// Real-time options of the loop thread (scene `loop.realtime`, `hapticd run --rt-*` flags): SCHED_FIFO
// priority, locked memory, CPU affinity and a pre-faulted stack. The OS calls live here only
// (realtime.cpp). Each option that cannot be had (no permission, no such CPU) is reported and the run
// goes on without it: a desk machine without CAP_SYS_NICE still runs, the summary says what it got.
#pragma once

#include <string>

namespace hapticd::loop {

struct RealtimeOptions {
  int priority = 0;          // SCHED_FIFO priority of the loop thread, 1..99; 0 = the normal scheduler
  bool lock_memory = false;  // mlockall(MCL_CURRENT | MCL_FUTURE): no page faults from swapped-out pages
  int cpu = -1;              // pin the loop thread to this CPU; -1 = any CPU
  int stack_kib = 0;         // touch this much stack at start so the loop never faults a stack page; 0 = off

  bool any() const { return priority > 0 || lock_memory || cpu >= 0 || stack_kib > 0; }
};

// Limits of the options (checked at compile, documented in engine/loop/README.md).
inline constexpr int kMaxRealtimePriority = 99;
inline constexpr int kMaxPrefaultStackKib = 8192;  // the default main-thread stack limit (ulimit -s) is 8 MiB

// What was obtained, one entry per requested option.
struct RealtimeStatus {
  bool requested = false;  // any option asked for
  bool all_ok = true;      // every requested option obtained
  bool fifo = false;       // SCHED_FIFO obtained (leave_realtime() gives it back after the loop)
  // e.g. "SCHED_FIFO 80 ok, memory locked ok, CPU 1 ok, stack 512 KiB pre-faulted";
  // a failed one reads "SCHED_FIFO 80 FAILED (Operation not permitted)"; "off" when none requested
  std::string text = "off";
};

// Applies `o` to the calling thread (the loop thread), before its first tick. Never throws; a failure
// of one option is recorded in the status and the others are still tried.
RealtimeStatus apply_realtime(const RealtimeOptions& o) noexcept;

// Back to the normal scheduler for the calling thread (after the loop: shut-down and plots need no
// priority over other processes). Memory stays locked and the affinity stays (harmless). Never throws.
void leave_realtime() noexcept;

}  // namespace hapticd::loop

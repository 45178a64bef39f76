#include "engine/loop/realtime.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace hapticd::loop {

namespace {

// Writes every page of `kib` KiB of this thread's stack, so the pages exist before the first tick.
// noinline + volatile: the compiler must neither inline the frame away nor drop the stores.
[[gnu::noinline]] void prefault_stack(int kib) noexcept {
  constexpr int kChunkKib = 64;  // frames of 64 KiB, recursively, so no single frame is large
  volatile unsigned char buf[kChunkKib * 1024];
  for (std::size_t i = 0; i < sizeof buf; i += 4096) buf[i] = 0;
  if (kib > kChunkKib) prefault_stack(kib - kChunkKib);
  buf[0] = buf[sizeof buf - 1];
}

std::string failed(int err) { return std::string(" FAILED (") + std::strerror(err) + ")"; }

}  // namespace

RealtimeStatus apply_realtime(const RealtimeOptions& o) noexcept {
  RealtimeStatus s;
  s.requested = o.any();
  if (!s.requested) {
    s.text = "off";
    return s;
  }
  s.text.clear();
  try {
    auto add = [&s](const std::string& part, bool ok) {
      s.text += (s.text.empty() ? "" : ", ") + part;
      s.all_ok = s.all_ok && ok;
    };
    // memory first: the stack pages touched below are then locked as well
    if (o.lock_memory) {
      const bool ok = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
      add(std::string("memory locked") + (ok ? " ok" : failed(errno)), ok);
    }
    if (o.cpu >= 0) {
      cpu_set_t set;
      CPU_ZERO(&set);
      int err = EINVAL;
      if (o.cpu < CPU_SETSIZE) {
        CPU_SET(static_cast<std::size_t>(o.cpu), &set);
        err = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
      }
      add("CPU " + std::to_string(o.cpu) + (err == 0 ? " ok" : failed(err)), err == 0);
    }
    if (o.priority > 0) {
      sched_param p{};
      p.sched_priority = o.priority;
      const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
      s.fifo = err == 0;
      add("SCHED_FIFO " + std::to_string(o.priority) + (err == 0 ? " ok" : failed(err)), err == 0);
    }
    if (o.stack_kib > 0) {
      prefault_stack(o.stack_kib);
      add("stack " + std::to_string(o.stack_kib) + " KiB pre-faulted", true);
    }
  } catch (...) {  // std::string out of memory: report rather than throw from the loop's start
    s.all_ok = false;
    s.text = "unknown (out of memory while reporting)";
  }
  return s;
}

void leave_realtime() noexcept {
  sched_param p{};
  p.sched_priority = 0;
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &p);
}

}  // namespace hapticd::loop

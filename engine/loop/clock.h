// The two clocks. Real-time: tick k starts at t0 + k·period (CLOCK_MONOTONIC), reached by an
// absolute sleep to `spin` before the deadline and a busy-wait for the rest (sleep wake-up jitter on
// Linux is tens of µs; the spin removes it). Offline: no waiting; simulated time still advances by
// exactly 1/rate per tick, so results do not depend on the machine.
#pragma once

#include <cstdint>

#include "engine/core/monotonic_clock.h"  // monotonic_ns()

namespace hapticd::loop {

// Sleeps until spin_ns before t_ns, then spins until t_ns. Returns at once if t_ns has passed.
// A signal may cut the sleep short; the spin then covers the rest. Real-time safe.
void wait_until_ns(std::uint64_t t_ns, std::uint64_t spin_ns) noexcept;

// Where the runner takes its time from. The default is CLOCK_MONOTONIC with wait_until_ns; tests pass
// a fake one to force deadline misses deterministically (a stall is a jump of its time).
class TickClock {
 public:
  virtual ~TickClock() = default;
  virtual std::uint64_t now_ns() noexcept = 0;
  virtual void wait_until_ns(std::uint64_t t_ns, std::uint64_t spin_ns) noexcept = 0;
};

class MonotonicClock final : public TickClock {
 public:
  std::uint64_t now_ns() noexcept override { return monotonic_ns(); }
  void wait_until_ns(std::uint64_t t_ns, std::uint64_t spin_ns) noexcept override {
    loop::wait_until_ns(t_ns, spin_ns);
  }
};

}  // namespace hapticd::loop

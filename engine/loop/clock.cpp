#include "engine/loop/clock.h"

#include <cerrno>
#include <ctime>

namespace hapticd::loop {

void wait_until_ns(std::uint64_t t_ns, std::uint64_t spin_ns) noexcept {
  if (t_ns > spin_ns) {
    const std::uint64_t sleep_to = t_ns - spin_ns;
    if (monotonic_ns() < sleep_to) {
      timespec ts{};
      ts.tv_sec = static_cast<time_t>(sleep_to / 1000000000ull);
      ts.tv_nsec = static_cast<long>(sleep_to % 1000000000ull);
      // EINTR (a signal) ends the sleep early; the caller checks its stop flag after the tick.
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    }
  }
  while (monotonic_ns() < t_ns) {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
}

}  // namespace hapticd::loop

// The one monotonic clock (CLOCK_MONOTONIC): the loop's real-time clock, the serial drivers'
// timestamps, link timeouts and heartbeats all read it. Real-time safe.
#pragma once

#include <cstdint>
#include <ctime>

namespace hapticd {

// Monotonic time in ns since an arbitrary epoch (boot).
inline std::uint64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}

}  // namespace hapticd

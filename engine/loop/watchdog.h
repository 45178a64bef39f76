// The watchdog: counts real-time deadline misses and trips after `limit` in a row. Tripping latches
// the devices to neutral for the rest of the run (the runner does it and records why).
#pragma once

#include <cstdint>

namespace hapticd::loop {

class Watchdog {
 public:
  explicit Watchdog(int limit) : limit_(limit < 1 ? 1 : static_cast<std::uint64_t>(limit)) {}

  // Feeds one tick's outcome; true exactly once, on the tick that trips it. Real-time safe.
  bool update(bool deadline_miss, std::uint64_t tick) noexcept {
    if (!deadline_miss) {
      consecutive_ = 0;
      return false;
    }
    ++misses_;
    ++consecutive_;
    if (consecutive_ > longest_) longest_ = consecutive_;
    if (!tripped_ && consecutive_ >= limit_) {
      tripped_ = true;
      trip_tick_ = tick;
      return true;
    }
    return false;
  }

  std::uint64_t misses() const noexcept { return misses_; }
  std::uint64_t consecutive() const noexcept { return consecutive_; }
  std::uint64_t longest_streak() const noexcept { return longest_; }
  std::uint64_t limit() const noexcept { return limit_; }
  bool tripped() const noexcept { return tripped_; }
  std::uint64_t trip_tick() const noexcept { return trip_tick_; }

 private:
  std::uint64_t limit_;
  std::uint64_t misses_ = 0;
  std::uint64_t consecutive_ = 0;
  std::uint64_t longest_ = 0;
  bool tripped_ = false;
  std::uint64_t trip_tick_ = 0;
};

}  // namespace hapticd::loop

// The watchdog: counts real-time deadline misses and trips after `misses` in a row (a stall). On a trip
// the devices go neutral in that tick (the runner sends neutral() at once). Then, by policy:
//   recover (default): after `stable_s` without a miss streak of half a stall (isolated misses of a
//                      loaded machine do not count) the devices resume, their forces ramped linearly
//                      from 0 to 1 over `ramp_s` (force_scale(), applied before the device IK); the
//                      `max_trips`-th trip latches instead.
//   latch:             the first trip latches the devices neutral for the rest of the run (safety-critical
//                      set-ups: a person decides, not the loop).
// engine/loop/README.md "Watchdog" documents it. Real-time safe: no allocation, fixed-size event log.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

namespace hapticd::loop {

enum class WatchdogPolicy { kRecover, kLatch };
inline constexpr std::array<const char*, 2> kWatchdogPolicyNames = {"recover", "latch"};

// The scene's `loop.watchdog` (engine/loop/README.md); the defaults are the documented ones.
struct WatchdogParams {
  int misses = 10;  // consecutive deadline misses that trip it (a stall)
  WatchdogPolicy policy = WatchdogPolicy::kRecover;
  double stable_s = 0.5;  // recover: this long without a miss before resuming, s
  double ramp_s = 0.25;   // recover: force ramp 0 → 1 after resuming, s (0 = a step)
  int max_trips = 3;      // recover: the trip that latches (1 = like latch)
};

// Trips and recoveries kept with their ticks (counts are exact beyond these).
inline constexpr int kMaxWatchdogEvents = 16;

class Watchdog {
 public:
  enum class State { kArmed, kTripped, kRamping, kLatched };
  enum class Event { kNone, kTripped, kLatched, kRecovered };

  // rate_hz turns the stable period and the ramp into ticks.
  Watchdog(const WatchdogParams& p, double rate_hz) noexcept
      : limit_(static_cast<std::uint64_t>(std::max(1, p.misses))),
        latch_on_trip_(p.policy == WatchdogPolicy::kLatch ? 1u : static_cast<std::uint64_t>(std::max(1, p.max_trips))),
        restart_streak_((limit_ + 1) / 2),
        stable_ticks_(std::max<std::uint64_t>(1, ticks(p.stable_s, rate_hz))),
        ramp_ticks_(ticks(p.ramp_s, rate_hz)) {}

  // Feeds one tick's outcome (after the tick wrote the devices). Returns what changed in this tick:
  // kTripped / kLatched (devices neutral at once), kRecovered (the ramp starts next tick). Real-time safe.
  Event update(bool deadline_miss, std::uint64_t tick) noexcept {
    if (deadline_miss) {
      ++misses_;
      ++consecutive_;
      longest_ = std::max(longest_, consecutive_);
    } else {
      consecutive_ = 0;
    }
    switch (state_) {
      case State::kLatched:
        return Event::kNone;
      case State::kTripped:
        // isolated misses (a loaded machine) do not restart the stable period; a streak of half a stall does
        stable_ = consecutive_ >= restart_streak_ ? 0 : stable_ + 1;
        if (stable_ < stable_ticks_) return Event::kNone;
        if (recoveries_ < kMaxWatchdogEvents) recover_ticks_[recoveries_] = tick;
        ++recoveries_;
        state_ = ramp_ticks_ > 0 ? State::kRamping : State::kArmed;
        ramp_done_ = 0;
        return Event::kRecovered;
      case State::kRamping:
        if (++ramp_done_ >= ramp_ticks_) state_ = State::kArmed;
        [[fallthrough]];
      case State::kArmed:
        if (consecutive_ < limit_) return Event::kNone;
        if (trips_ < kMaxWatchdogEvents) trip_ticks_[trips_] = tick;
        ++trips_;
        stable_ = 0;
        if (trips_ >= latch_on_trip_) {
          state_ = State::kLatched;
          latch_tick_ = tick;
          return Event::kLatched;
        }
        state_ = State::kTripped;
        return Event::kTripped;
    }
    return Event::kNone;
  }

  // Devices held at neutral by the watchdog (tripped, not yet recovered, or latched).
  bool holding() const noexcept { return state_ == State::kTripped || state_ == State::kLatched; }
  // Scale of the devices' forces for the next tick: 0 while holding, the ramp, then 1.
  double force_scale() const noexcept {
    if (holding()) return 0.0;
    if (state_ != State::kRamping) return 1.0;
    return static_cast<double>(ramp_done_ + 1) / static_cast<double>(ramp_ticks_ + 1);
  }

  State state() const noexcept { return state_; }
  std::uint64_t misses() const noexcept { return misses_; }
  std::uint64_t consecutive() const noexcept { return consecutive_; }
  std::uint64_t longest_streak() const noexcept { return longest_; }
  std::uint64_t limit() const noexcept { return limit_; }
  std::uint64_t trips() const noexcept { return trips_; }
  std::uint64_t recoveries() const noexcept { return recoveries_; }
  bool latched() const noexcept { return state_ == State::kLatched; }
  std::uint64_t latch_tick() const noexcept { return latch_tick_; }
  // The first kMaxWatchdogEvents trip / recovery ticks.
  const std::array<std::uint64_t, kMaxWatchdogEvents>& trip_ticks() const noexcept { return trip_ticks_; }
  const std::array<std::uint64_t, kMaxWatchdogEvents>& recover_ticks() const noexcept { return recover_ticks_; }

 private:
  static std::uint64_t ticks(double s, double rate_hz) noexcept {
    const double t = s * rate_hz + 0.5;
    return t > 0.0 ? static_cast<std::uint64_t>(t) : 0;
  }

  std::uint64_t limit_;
  std::uint64_t latch_on_trip_;
  std::uint64_t restart_streak_;  // a miss streak this long (half a stall, rounded up) restarts the stable period
  std::uint64_t stable_ticks_;
  std::uint64_t ramp_ticks_;
  State state_ = State::kArmed;
  std::uint64_t misses_ = 0;
  std::uint64_t consecutive_ = 0;
  std::uint64_t longest_ = 0;
  std::uint64_t stable_ = 0;
  std::uint64_t ramp_done_ = 0;
  std::uint64_t trips_ = 0;
  std::uint64_t recoveries_ = 0;
  std::uint64_t latch_tick_ = 0;
  std::array<std::uint64_t, kMaxWatchdogEvents> trip_ticks_{};
  std::array<std::uint64_t, kMaxWatchdogEvents> recover_ticks_{};
};

}  // namespace hapticd::loop

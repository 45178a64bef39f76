// Per-tick timing statistics without allocation on the hot path: a histogram preallocated at
// construction (fixed-width bins up to a ceiling, plus exact count, sum, min and max).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace hapticd::loop {

struct TimingSummary {
  std::uint64_t count = 0;
  double mean_us = 0.0;
  double p50_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
  double min_us = 0.0;
};

class TimingHistogram {
 public:
  // bin_us: resolution of the percentiles; values above max_us land in one overflow bin (the
  // reported percentile is then max_us's bin edge, the exact max is kept separately).
  explicit TimingHistogram(double bin_us = 0.1, double max_us = 20000.0);

  void add(double value_us) noexcept;  // real-time safe
  void reset() noexcept;

  std::uint64_t count() const noexcept { return count_; }
  double mean_us() const noexcept { return count_ ? sum_us_ / static_cast<double>(count_) : 0.0; }
  double max_us() const noexcept { return count_ ? max_us_ : 0.0; }
  double min_us() const noexcept { return count_ ? min_us_ : 0.0; }
  // Upper edge of the bin holding the p-quantile (p in [0, 1]); 0 when empty.
  double percentile_us(double p) const noexcept;
  TimingSummary summary() const noexcept;

 private:
  double bin_us_;
  double max_bin_us_;
  std::vector<std::uint32_t> bins_;  // last bin: overflow
  std::uint64_t count_ = 0;
  double sum_us_ = 0.0;
  double max_us_ = 0.0;
  double min_us_ = 0.0;
};

// Per-stage wall time of one tick (Data::timing.stages), written when `enabled` (the runner sets it from
// RunOptions::stage_timing; benchmarks that call step_sense/step_act themselves may set it too). Two
// clock reads per timed part (CLOCK_MONOTONIC, vDSO: tens of ns each); nothing allocates.
inline constexpr int kNumTimedStages = 12;  // = kNumSenseStages + kNumActStages (static_assert in step.cpp)
struct StageTimes {
  bool enabled = false;
  std::array<double, kNumTimedStages> stage_us{};  // pipeline order: calibrate ... device, µs
  double read_glove_us = 0.0;                      // GloveDriver::read (+ health), µs (runner)
  double write_devices_us = 0.0;                   // write devices (DeviceDriver::write or neutral), µs (runner)
  double snapshot_us = 0.0;  // every TickSink's on_tick of the PREVIOUS tick (this tick's runs after the sinks read it)
};

}  // namespace hapticd::loop

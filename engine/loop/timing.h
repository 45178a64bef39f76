// Per-tick timing statistics without allocation on the hot path: a histogram preallocated at
// construction (fixed-width bins up to a ceiling, plus exact count, sum, min and max).
#pragma once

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

}  // namespace hapticd::loop

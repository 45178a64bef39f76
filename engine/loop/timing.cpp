#include "engine/loop/timing.h"

#include <algorithm>
#include <cmath>

namespace hapticd::loop {

TimingHistogram::TimingHistogram(double bin_us, double max_us)
    : bin_us_(bin_us), max_bin_us_(max_us), bins_(static_cast<std::size_t>(std::ceil(max_us / bin_us)) + 1, 0u) {}

void TimingHistogram::add(double value_us) noexcept {
  const double v = std::isfinite(value_us) ? std::max(0.0, value_us) : max_bin_us_;
  const std::size_t last = bins_.size() - 1;
  const std::size_t i = v >= max_bin_us_ ? last : std::min(last, static_cast<std::size_t>(v / bin_us_));
  ++bins_[i];
  if (count_ == 0) {
    max_us_ = min_us_ = v;
  } else {
    max_us_ = std::max(max_us_, v);
    min_us_ = std::min(min_us_, v);
  }
  ++count_;
  sum_us_ += v;
}

void TimingHistogram::reset() noexcept {
  std::fill(bins_.begin(), bins_.end(), 0u);
  count_ = 0;
  sum_us_ = max_us_ = min_us_ = 0.0;
}

double TimingHistogram::percentile_us(double p) const noexcept {
  if (count_ == 0) return 0.0;
  // smallest bin whose cumulative count reaches ceil(p * count)
  const auto rank =
      static_cast<std::uint64_t>(std::max(1.0, std::ceil(std::clamp(p, 0.0, 1.0) * static_cast<double>(count_))));
  std::uint64_t cum = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    cum += bins_[i];
    if (cum >= rank) {
      if (i == bins_.size() - 1) return max_us_;  // overflow bin: the exact max bounds it
      return std::min(max_us_, static_cast<double>(i + 1) * bin_us_);
    }
  }
  return max_us_;
}

TimingSummary TimingHistogram::summary() const noexcept {
  return {count_, mean_us(), percentile_us(0.5), percentile_us(0.99), max_us(), min_us()};
}

}  // namespace hapticd::loop

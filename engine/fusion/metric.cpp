#include "engine/fusion/metric.h"

#include <algorithm>

namespace hapticd::fusion {

OrientationError orientation_error(const Quat& q_est, const Quat& q_ref) noexcept {
  const Quat d = (q_est.normalized() * q_ref.normalized().conjugate()).normalized();
  const double w = d.w(), z = d.z();
  OrientationError e;
  e.total_rad = 2.0 * std::acos(std::min(1.0, std::abs(w)));
  e.heading_rad = 2.0 * std::atan(std::abs(z / w));
  e.inclination_rad = 2.0 * std::acos(std::min(1.0, std::sqrt(w * w + z * z)));
  return e;
}

void RmseAccumulator::add(const Quat& q_est, const Quat& q_ref) noexcept {
  const OrientationError e = orientation_error(q_est, q_ref);
  s_total_ += e.total_rad * e.total_rad;
  s_heading_ += e.heading_rad * e.heading_rad;
  s_incl_ += e.inclination_rad * e.inclination_rad;
  ++n_;
}

namespace {
double rmse_deg(double s, std::size_t n) { return n == 0 ? 0.0 : rad_to_deg(std::sqrt(s / static_cast<double>(n))); }
}  // namespace

double RmseAccumulator::total_deg() const noexcept { return rmse_deg(s_total_, n_); }
double RmseAccumulator::heading_deg() const noexcept { return rmse_deg(s_heading_, n_); }
double RmseAccumulator::inclination_deg() const noexcept { return rmse_deg(s_incl_, n_); }

}  // namespace hapticd::fusion

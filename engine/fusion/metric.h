// The BROAD error metric (Laidig et al. 2021, example_code/broad_utils.py), exactly:
// d = q ⊗ r⁻¹ (error in the earth frame), total = 2·acos|d_w|, heading = 2·atan(|d_z/d_w|),
// inclination = 2·acos√(d_w² + d_z²); RMSE in degrees over the samples that count.
#pragma once

#include <cstddef>

#include "engine/core/math.h"

namespace hapticd::fusion {

struct OrientationError {
  double total_rad = 0, heading_rad = 0, inclination_rad = 0;
};

OrientationError orientation_error(const Quat& q_est, const Quat& q_ref) noexcept;

// Accumulates squared errors; rmse in degrees.
class RmseAccumulator {
 public:
  void add(const Quat& q_est, const Quat& q_ref) noexcept;
  std::size_t samples() const noexcept { return n_; }
  double total_deg() const noexcept;
  double heading_deg() const noexcept;
  double inclination_deg() const noexcept;

 private:
  double s_total_ = 0, s_heading_ = 0, s_incl_ = 0;
  std::size_t n_ = 0;
};

}  // namespace hapticd::fusion

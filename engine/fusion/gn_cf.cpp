#include "engine/fusion/gn_cf.h"

#include <algorithm>

#include "engine/fusion/gauss_newton.h"

namespace hapticd::fusion {

std::vector<ParamDef> GnCfParams::defs() {
  return {{"tau_s", &tau_s, "complementary time constant, s (0.49)"},
          {"k", &k, "fixed blend gain K, 0 = from tau_s (0)"},
          {"iterations", &iterations, "Gauss-Newton iterations per tick (3)"},
          {"mag_hold_s", &mag_hold_s, "longest gyro-carried magnetometer hold, s (0.5)"}};
}

GnCfFilter::GnCfFilter(const GnCfParams& p, double nominal_dt_s) noexcept
    : OrientationFilter(nominal_dt_s), p_(p), iterations_(std::clamp(static_cast<int>(p.iterations), 1, 10)) {}

void GnCfFilter::do_init(const Quat& q_WS) noexcept {
  q_ = q_WS;
  warmup_ = 3;
  held_.forget();
}

void GnCfFilter::do_update(const Vec3& gyr, const Vec3* acc, const Vec3* mag, double dt) noexcept {
  // gyroscope: first-order quaternion integration, as in the report
  Quat dq = q_ * Quat(0.0, gyr.x(), gyr.y(), gyr.z());
  Quat q_gyro(q_.w() + 0.5 * dt * dq.w(), q_.x() + 0.5 * dt * dq.x(), q_.y() + 0.5 * dt * dq.y(), q_.z() + 0.5 * dt * dq.z());
  q_gyro.normalize();

  held_.update(mag, gyr, dt);
  if (acc == nullptr) {
    q_ = q_gyro;
    return;
  }
  const Vec3* m = held_.get(p_.mag_hold_s);
  Quat q_gn = gauss_newton(q_, *acc, m, iterations_);
  if (warmup_ > 0) {
    --warmup_;
    q_ = q_gn;
    return;
  }
  if (q_gn.dot(q_gyro) < 0.0) q_gn.coeffs() = -q_gn.coeffs();  // sign check before blending
  const double K = (p_.k > 0.0 && p_.k < 1.0) ? p_.k : p_.tau_s / (p_.tau_s + dt);
  q_.coeffs() = K * q_gyro.coeffs() + (1.0 - K) * q_gn.coeffs();
  q_.normalize();
}

}  // namespace hapticd::fusion

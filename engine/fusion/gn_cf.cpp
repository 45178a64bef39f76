#include "engine/fusion/gn_cf.h"

#include <algorithm>

#include "engine/fusion/gauss_newton.h"

namespace hapticd::fusion {

GnCfCoeffs GnCf::setup(const GnCfParams& p, double /*nominal_dt_s*/) noexcept {
  return {p, std::clamp(static_cast<int>(p.iterations), 1, 10)};
}

void GnCf::init(const GnCfCoeffs& /*c*/, GnCfState& s, const Quat& q_WS) noexcept {
  s.q = q_WS;
  s.warmup = 3;
  s.held.forget();
}

void GnCf::update(const GnCfCoeffs& c, GnCfState& s, const Vec3& gyr, const Vec3* acc, const Vec3* mag,
                  double dt) noexcept {
  // gyroscope: first-order quaternion integration, as in the report
  const Quat& q = s.q;
  Quat dq = q * Quat(0.0, gyr.x(), gyr.y(), gyr.z());
  Quat q_gyro(q.w() + 0.5 * dt * dq.w(), q.x() + 0.5 * dt * dq.x(), q.y() + 0.5 * dt * dq.y(),
              q.z() + 0.5 * dt * dq.z());
  q_gyro.normalize();

  s.held.update(mag, gyr, dt);
  if (acc == nullptr) {
    s.q = q_gyro;
    return;
  }
  const Vec3* m = s.held.get(c.p.mag_hold_s);
  Quat q_gn = gauss_newton(s.q, *acc, m, c.iterations);
  if (s.warmup > 0) {
    --s.warmup;
    s.q = q_gn;
    return;
  }
  if (q_gn.dot(q_gyro) < 0.0) q_gn.coeffs() = -q_gn.coeffs();  // sign check before blending
  const double K = (c.p.k > 0.0 && c.p.k < 1.0) ? c.p.k : c.p.tau_s / (c.p.tau_s + dt);
  s.q.coeffs() = K * q_gyro.coeffs() + (1.0 - K) * q_gn.coeffs();
  s.q.normalize();
}

}  // namespace hapticd::fusion

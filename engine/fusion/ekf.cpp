#include "engine/fusion/ekf.h"

#include <Eigen/Cholesky>
#include <algorithm>

#include "engine/fusion/gauss_newton.h"
#include "engine/fusion/held_field.h"

namespace hapticd::fusion {

EkfCoeffs Ekf::setup(const EkfParams& p, double /*nominal_dt_s*/) noexcept {
  return {p, std::clamp(static_cast<int>(p.iterations), 1, 10)};
}

void Ekf::init(const EkfCoeffs& /*c*/, EkfState& s, const Quat& q) noexcept {
  using Mat7 = EkfState::Mat7;
  s.x.setZero();
  s.x(3) = q.w();
  s.x(4) = q.x();
  s.x(5) = q.y();
  s.x(6) = q.z();
  s.P = Mat7::Identity() * 1e-2;
  s.held.forget();
}

void Ekf::update(const EkfCoeffs& c, EkfState& s, const Vec3& gyr, const Vec3* acc, const Vec3* mag,
                 double dt) noexcept {
  using Vec7 = EkfState::Vec7;
  using Mat7 = EkfState::Mat7;
  Vec7& x = s.x;
  Mat7& P = s.P;
  s.held.update(mag, gyr, dt);
  // prediction
  const double a = std::exp(-dt / std::max(c.p.tau_w_s, 1e-6));
  const Vec3 w = x.head<3>();
  const double qw = x(3), qx = x(4), qy = x(5), qz = x(6);
  // q ⊗ [0, ω] = Xi(q) ω = Omega(ω) q
  Eigen::Matrix<double, 4, 3> Xi;
  Xi << -qx, -qy, -qz,  //
      qw, -qz, qy,      //
      qz, qw, -qx,      //
      -qy, qx, qw;
  Eigen::Matrix4d Om;
  Om << 0, -w.x(), -w.y(), -w.z(),  //
      w.x(), 0, w.z(), -w.y(),      //
      w.y(), -w.z(), 0, w.x(),      //
      w.z(), w.y(), -w.x(), 0;
  Vec7 xp;
  xp.head<3>() = a * w;
  xp.tail<4>() = x.tail<4>() + 0.5 * dt * Xi * w;
  Mat7 F = Mat7::Zero();
  F.topLeftCorner<3, 3>() = a * Mat3::Identity();
  F.bottomLeftCorner<4, 3>() = 0.5 * dt * Xi;
  F.bottomRightCorner<4, 4>() = Eigen::Matrix4d::Identity() + 0.5 * dt * Om;
  Mat7 Q = Mat7::Zero();
  Q.diagonal().head<3>().setConstant(c.p.sigma_w_proc * c.p.sigma_w_proc * dt);
  Q.diagonal().tail<4>().setConstant(c.p.sigma_q_proc * c.p.sigma_q_proc * dt);
  P = F * P * F.transpose() + Q;
  xp.tail<4>().normalize();

  // measurement: gyro always; q_GN when the accelerometer is there
  Vec7 z = xp;
  Vec7 r = Vec7::Zero();
  z.head<3>() = gyr;
  r.head<3>().setConstant(c.p.sigma_gyr * c.p.sigma_gyr);
  const Quat q_pred(xp(3), xp(4), xp(5), xp(6));
  if (acc != nullptr) {
    Quat q_gn = gauss_newton(q_pred, *acc, s.held.get(c.p.mag_hold_s), c.iterations);
    if (q_gn.dot(q_pred) < 0.0) q_gn.coeffs() = -q_gn.coeffs();
    z.tail<4>() << q_gn.w(), q_gn.x(), q_gn.y(), q_gn.z();
    r.tail<4>().setConstant(c.p.sigma_q * c.p.sigma_q);
  } else {
    r.tail<4>().setConstant(1e6);  // no quaternion observation this tick
  }
  Mat7 S = P;
  S.diagonal() += r;
  const Eigen::LDLT<Mat7> ldlt(S);
  const Mat7 K = ldlt.solve(P).transpose();  // K = P S⁻¹ (P, S symmetric)
  x = xp + K * (z - xp);
  P = (Mat7::Identity() - K) * P;
  P = 0.5 * (P + P.transpose());
  x.tail<4>().normalize();
}

}  // namespace hapticd::fusion

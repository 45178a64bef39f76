#include "engine/fusion/ekf.h"

#include <Eigen/Cholesky>
#include <algorithm>

#include "engine/fusion/gauss_newton.h"
#include "engine/fusion/held_field.h"

namespace hapticd::fusion {

std::vector<ParamDef> EkfParams::defs() {
  return {{"tau_w_s", &tau_w_s, "Gauss-Markov time constant of the rate, s (0.5)"},
          {"sigma_w_proc", &sigma_w_proc, "rate process noise, rad/s per sqrt(s) (10)"},
          {"sigma_q_proc", &sigma_q_proc, "quaternion process noise, per sqrt(s) (1e-3)"},
          {"sigma_gyr", &sigma_gyr, "gyroscope measurement noise, rad/s (0.01)"},
          {"sigma_q", &sigma_q, "Gauss-Newton quaternion measurement noise (0.1)"},
          {"iterations", &iterations, "Gauss-Newton iterations per tick (3)"},
          {"mag_hold_s", &mag_hold_s, "longest gyro-carried magnetometer hold, s (0.5)"}};
}

EkfFilter::EkfFilter(const EkfParams& p, double nominal_dt_s) noexcept
    : OrientationFilter(nominal_dt_s), p_(p), iterations_(std::clamp(static_cast<int>(p.iterations), 1, 10)) {}

void EkfFilter::do_init(const Quat& q) noexcept {
  x_.setZero();
  x_(3) = q.w();
  x_(4) = q.x();
  x_(5) = q.y();
  x_(6) = q.z();
  P_ = Mat7::Identity() * 1e-2;
  held_.forget();
}

void EkfFilter::do_update(const Vec3& gyr, const Vec3* acc, const Vec3* mag, double dt) noexcept {
  held_.update(mag, gyr, dt);
  // prediction
  const double a = std::exp(-dt / std::max(p_.tau_w_s, 1e-6));
  const Vec3 w = x_.head<3>();
  const double qw = x_(3), qx = x_(4), qy = x_(5), qz = x_(6);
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
  xp.tail<4>() = x_.tail<4>() + 0.5 * dt * Xi * w;
  Mat7 F = Mat7::Zero();
  F.topLeftCorner<3, 3>() = a * Mat3::Identity();
  F.bottomLeftCorner<4, 3>() = 0.5 * dt * Xi;
  F.bottomRightCorner<4, 4>() = Eigen::Matrix4d::Identity() + 0.5 * dt * Om;
  Mat7 Q = Mat7::Zero();
  Q.diagonal().head<3>().setConstant(p_.sigma_w_proc * p_.sigma_w_proc * dt);
  Q.diagonal().tail<4>().setConstant(p_.sigma_q_proc * p_.sigma_q_proc * dt);
  P_ = F * P_ * F.transpose() + Q;
  xp.tail<4>().normalize();

  // measurement: gyro always; q_GN when the accelerometer is there
  Vec7 z = xp;
  Vec7 r = Vec7::Zero();
  z.head<3>() = gyr;
  r.head<3>().setConstant(p_.sigma_gyr * p_.sigma_gyr);
  const Quat q_pred(xp(3), xp(4), xp(5), xp(6));
  if (acc != nullptr) {
    Quat q_gn = gauss_newton(q_pred, *acc, held_.get(p_.mag_hold_s), iterations_);
    if (q_gn.dot(q_pred) < 0.0) q_gn.coeffs() = -q_gn.coeffs();
    z.tail<4>() << q_gn.w(), q_gn.x(), q_gn.y(), q_gn.z();
    r.tail<4>().setConstant(p_.sigma_q * p_.sigma_q);
  } else {
    r.tail<4>().setConstant(1e6);  // no quaternion observation this tick
  }
  Mat7 S = P_;
  S.diagonal() += r;
  const Eigen::LDLT<Mat7> ldlt(S);
  const Mat7 K = ldlt.solve(P_).transpose();  // K = P S⁻¹ (P, S symmetric)
  x_ = xp + K * (z - xp);
  P_ = (Mat7::Identity() - K) * P_;
  P_ = 0.5 * (P_ + P_.transpose());
  x_.tail<4>().normalize();
}

}  // namespace hapticd::fusion

// ekf: Marins' quaternion EKF (J. L. Marins, X. Yun, E. R. Bachmann, R. B. McGhee, M. J. Zyda, "An extended
// Kalman filter for quaternion-based orientation estimation using MARG sensors", IROS 2001), in the form
// of Comotti's KalmanFilter_V14_GN.m:
//   state x = [ω (3, rad/s); q (4, w x y z)], ω a first-order Gauss-Markov process with time constant tau
//   ω⁺ = e^(−dt/τ) ω,   q⁺ = q + ½ dt q ⊗ [0, ω]                         (Jacobian F, real dt)
//   measurement z = [ω_gyro; q_GN] with q_GN the Gauss-Newton observation (gauss_newton.h) seeded by the
//   prediction and sign-aligned with it, so H = I₇ and the update is linear; q renormalised after it.
// Q = diag(σ_ω,proc² dt I₃, σ_q,proc² dt I₄), R = diag(σ_gyr² I₃, σ_q² I₄). Fixed-size matrices: no allocation.
// Slow magnetometer: the last field sample is carried along by the gyroscope between samples.
#pragma once

#include <vector>

#include "engine/fusion/filter.h"
#include "engine/fusion/held_field.h"
#include "engine/fusion/params.h"

namespace hapticd::fusion {

struct EkfParams {
  double tau_w_s = 0.5;            // Gauss-Markov time constant of ω (s). Default 0.5
  double sigma_w_proc = 10.0;      // process noise of ω (rad/s per √s). Default 10
  double sigma_q_proc = 1e-3;      // process noise of q (per √s). Default 1e-3
  double sigma_gyr = 0.01;         // gyroscope measurement noise (rad/s). Default 0.01
  double sigma_q = 0.1;            // Gauss-Newton quaternion measurement noise. Default 0.1
  double iterations = 3;           // Gauss-Newton iterations. Default 3
  double mag_hold_s = 0.5;         // longest gyro-carried magnetometer hold (s). Default 0.5
  std::vector<ParamDef> defs();
};

class EkfFilter final : public OrientationFilter {
 public:
  EkfFilter(const EkfParams& p, double nominal_dt_s) noexcept;
  std::string_view name() const noexcept override { return "ekf"; }

 private:
  using Vec7 = Eigen::Matrix<double, 7, 1>;
  using Mat7 = Eigen::Matrix<double, 7, 7>;
  void do_init(const Quat& q_WS) noexcept override;
  void do_update(const Vec3& gyr, const Vec3* acc, const Vec3* mag, double dt) noexcept override;
  Quat do_q_WS() const noexcept override { return Quat(x_(3), x_(4), x_(5), x_(6)); }
  // turns the quaternion part only: the rate states and the covariance survive (P is not rotated: at
  // ≤ 0.01 rad per call its q–ω cross terms barely change)
  void do_rotate_heading(double dpsi) noexcept override {
    const Quat q = (quat_about_z(dpsi) * do_q_WS()).normalized();
    x_(3) = q.w();
    x_(4) = q.x();
    x_(5) = q.y();
    x_(6) = q.z();
  }

  EkfParams p_;
  int iterations_;
  Vec7 x_ = Vec7::Zero();
  Mat7 P_ = Mat7::Identity();
  HeldField held_;  // last field sample, carried along by the gyroscope
};

}  // namespace hapticd::fusion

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

#include <string_view>

#include "engine/fusion/filter.h"
#include "engine/fusion/held_field.h"
#include "engine/fusion/params.h"

namespace hapticd::fusion {

struct EkfParams {
  double tau_w_s = 0.5;        // Gauss-Markov time constant of ω (s). Default 0.5
  double sigma_w_proc = 10.0;  // process noise of ω (rad/s per √s). Default 10
  double sigma_q_proc = 1e-3;  // process noise of q (per √s). Default 1e-3
  double sigma_gyr = 0.01;     // gyroscope measurement noise (rad/s). Default 0.01
  double sigma_q = 0.1;        // Gauss-Newton quaternion measurement noise. Default 0.1
  double iterations = 3;       // Gauss-Newton iterations. Default 3
  double mag_hold_s = 0.5;     // longest gyro-carried magnetometer hold (s). Default 0.5
};

struct EkfCoeffs {
  EkfParams p;
  int iterations = 3;  // p.iterations as a count, clamped to 1…10
};

struct EkfState {
  using Vec7 = Eigen::Matrix<double, 7, 1>;
  using Mat7 = Eigen::Matrix<double, 7, 7>;
  Vec7 x = Vec7::Zero();      // [ω (rad/s); q (w x y z)]
  Mat7 P = Mat7::Identity();  // covariance of x
  HeldField held;             // last field sample, carried along by the gyroscope
};

struct Ekf {
  using Params = EkfParams;
  using Coeffs = EkfCoeffs;
  using State = EkfState;
  static constexpr std::string_view kName = "ekf";
  static constexpr std::string_view kSummary = "Marins' quaternion EKF, measurement [gyro; q_GN]";
  static constexpr ParamField<Params> kParams[] = {
      {"tau_w_s", &Params::tau_w_s, "s", 0.0, kUnbounded, "Gauss-Markov time constant of the rate state"},
      {"sigma_w_proc", &Params::sigma_w_proc, "rad/s/√s", 0.0, kUnbounded, "rate process noise"},
      {"sigma_q_proc", &Params::sigma_q_proc, "1/√s", 0.0, kUnbounded, "quaternion process noise"},
      {"sigma_gyr", &Params::sigma_gyr, "rad/s", 0.0, kUnbounded, "gyroscope measurement noise"},
      {"sigma_q", &Params::sigma_q, "", 0.0, kUnbounded, "Gauss-Newton quaternion measurement noise"},
      {"iterations", &Params::iterations, "", 1.0, 10.0, "Gauss-Newton iterations per tick"},
      {"mag_hold_s", &Params::mag_hold_s, "s", 0.0, kUnbounded, "longest gyro-carried magnetometer hold"}};

  static Coeffs setup(const Params& p, double nominal_dt_s) noexcept;
  static void init(const Coeffs& c, State& s, const Quat& q_WS) noexcept;
  static void update(const Coeffs& c, State& s, const Vec3& gyr, const Vec3* acc, const Vec3* mag, double dt) noexcept;
  static Quat q_WS(const State& s) noexcept { return Quat(s.x(3), s.x(4), s.x(5), s.x(6)); }
  // turns the quaternion part only: the rate states and the covariance survive (P is not rotated: at
  // ≤ 0.01 rad per call its q–ω cross terms barely change)
  static void rotate_heading(State& s, double dpsi) noexcept {
    const Quat q = (quat_about_z(dpsi) * q_WS(s)).normalized();
    s.x(3) = q.w();
    s.x(4) = q.x();
    s.x(5) = q.y();
    s.x(6) = q.z();
  }
  static uint32_t flags(const State&) noexcept { return 0; }
  static Vec3 gyr_bias(const State&) noexcept { return Vec3::Zero(); }
};

}  // namespace hapticd::fusion

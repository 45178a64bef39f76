// robust: the project's own filter, beyond the paper. Its structure follows the published VQF algorithm
// (D. Laidig, T. Seel, "VQF: Highly accurate IMU orientation estimation with bias estimation and magnetic
// disturbance rejection", Information Fusion 91, 2023; MIT-licensed reference code): we credit these ideas
// to it — strapdown integration in an almost-inertial frame, accelerometer low-pass filtering in that
// frame (which averages out linear acceleration, so fast translation does not tilt the estimate),
// inclination and heading corrected separately (the magnetometer can only change heading), rest
// detection, field norm/dip disturbance detection with a learned reference and new-field acceptance.
// The code is our own and differs where we found it better or cheaper on our data and hardware:
//  * the magnetometer gain uses the real time since the previous field sample (HMC5883L at 75 Hz beside
//    a 1 kHz gyro), and the field reference starts from the first sample (the glove starts undisturbed);
//  * gyroscope bias: a first-order estimate at rest, and in motion an integral of the inclination
//    correction (horizontal axes) and of the heading correction while the field is undisturbed (vertical
//    axis) instead of VQF's Kalman filter on low-passed rotation matrices — cheaper, no 3×3 inverse;
//  * acceleration rejection (optional): the inclination correction pauses, for at most acc_reject_max_s,
//    while the low-passed accelerometer disagrees with the estimated vertical (sustained acceleration);
//  * default time constants tuned once on the 22 shared BROAD trials (tests/bench/fusion).
// Frames: I = almost-inertial frame of the strapdown (q_IS), W6 = I corrected for inclination
// (q_W6 = q_inc ⊗ q_IS), W = W6 rotated about z by the heading offset delta.
#pragma once

#include <string_view>

#include "engine/fusion/filter.h"
#include "engine/fusion/params.h"

namespace hapticd::fusion {

struct RobustParams {
  double tau_acc_s = 3.0;              // inclination time constant (s). Default 3
  double tau_mag_s = 15.0;             // heading time constant (s). Default 15
  double acc_reject_deg = 0.0;         // pause inclination correction while the low-passed accelerometer is further
                                       // than this from the estimated vertical (°; 0 = off). Default 0
  double acc_reject_max_s = 5.0;       // longest pause; then the correction resumes (recovery) (s). Default 5
  double tau_bias_rest_s = 2.0;        // bias time constant at rest (s). Default 2
  double tau_bias_motion_s = 120.0;    // bias time constant in motion from inclination (s; 0 = off). Default 120
  double tau_bias_mag_s = 0.0;         // vertical bias time constant from heading correction (s; 0 = off). Default 0
  double bias_clip_dps = 2.0;          // largest bias estimate and correction rate used for it (°/s). Default 2
  double rest_th_gyr_dps = 2.0;        // rest: gyro deviation from its low-pass below this (°/s). Default 2
  double rest_th_acc_m_s2 = 0.5;       // rest: accelerometer deviation below this (m/s²). Default 0.5
  double rest_min_s = 1.5;             // rest: for at least this long (s). Default 1.5
  double rest_tau_s = 0.5;             // rest detection low-pass (s). Default 0.5
  double mag_norm_th = 0.15;           // disturbed if |norm − ref| > th·ref. Default 0.15
  double mag_dip_th_deg = 10.0;        // disturbed if |dip − ref| > th (°). Default 10
  double mag_current_tau_s = 0.05;     // low-pass of the current norm/dip (s). Default 0.05
  double mag_ref_tau_s = 10.0;         // reference adaptation while undisturbed (s). Default 10
  double mag_min_undisturbed_s = 0.5;  // undisturbed this long before the field is trusted again (s). Default 0.5
  double mag_new_s = 20.0;  // a steady new field seen this long during rotation becomes the reference (s). Default 20
  double mag_new_min_gyr_dps = 20.0;  // rotation needed to count towards a new field (°/s). Default 20
  double mag_max_reject_s = 60.0;     // longest full rejection; after that the gain is divided (s). Default 60
  double mag_reject_factor = 2.0;     // gain divisor after the longest rejection. Default 2
};

// Params → Coefficients (setup)
struct RobustCoeffs {
  RobustParams p;
  // 2nd-order Butterworth low-pass for the accelerometer, tau_acc at the nominal rate
  double b0 = 0, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
  double bias_clip = 0, rest_th_gyr2 = 0, rest_th_acc2 = 0, dip_th = 0;
  double cos_acc_reject = -2.0;  // below −1.5: acceleration rejection off
};

struct RobustState {
  Quat q_IS = Quat::Identity(), q_inc = Quat::Identity();
  double delta = 0.0;
  Vec3 z1 = Vec3::Zero(), z2 = Vec3::Zero(), acc_lp_I = Vec3::Zero();
  bool acc_lp_init = false;
  Vec3 bias = Vec3::Zero();
  Vec3 rest_gyr_lp = Vec3::Zero(), rest_acc_lp = Vec3::Zero();
  bool rest_lp_init = false;
  double rest_t = 0.0;
  bool rest = false, acc_rejected = false;
  double acc_reject_t = 0.0;
  double mag_dt = 0.0;  // time since the previous field sample
  bool mag_init = false;
  // field norm (µT) and dip (rad): current, reference, candidate for a new reference
  double cur_norm = 0, cur_dip = 0, ref_norm = 0, ref_dip = 0, cand_norm = 0, cand_dip = 0;
  double undisturbed_t = 0, cand_t = 0, reject_t = 0;
  bool mag_disturbed = false;
  double k_mag_init = 1.0;  // 1/N for the first samples: fast start of the heading offset
};

struct Robust {
  using Params = RobustParams;
  using Coeffs = RobustCoeffs;
  using State = RobustState;
  static constexpr std::string_view kName = "robust";
  static constexpr std::string_view kSummary = "the project's VQF-structured filter (bias, disturbance rejection)";
  static constexpr ParamField<Params> kParams[] = {
      {"tau_acc_s", &Params::tau_acc_s, "s", 0.0, kUnbounded, "inclination time constant"},
      {"tau_mag_s", &Params::tau_mag_s, "s", 0.0, kUnbounded, "heading time constant"},
      {"acc_reject_deg", &Params::acc_reject_deg, "°", 0.0, 180.0,
       "a sample this far from the estimated vertical is replaced by gravity; 0 = off"},
      {"acc_reject_max_s", &Params::acc_reject_max_s, "s", 0.0, kUnbounded,
       "longest rejection in a row; then samples are trusted again"},
      {"tau_bias_rest_s", &Params::tau_bias_rest_s, "s", 0.0, kUnbounded, "gyro bias time constant at rest"},
      {"tau_bias_motion_s", &Params::tau_bias_motion_s, "s", 0.0, kUnbounded,
       "gyro bias time constant in motion (inclination correction); 0 = off"},
      {"tau_bias_mag_s", &Params::tau_bias_mag_s, "s", 0.0, kUnbounded,
       "vertical gyro bias time constant from the heading correction; 0 = off"},
      {"bias_clip_dps", &Params::bias_clip_dps, "°/s", 0.0, kUnbounded, "largest bias estimate"},
      {"rest_th_gyr_dps", &Params::rest_th_gyr_dps, "°/s", 0.0, kUnbounded, "rest: gyro deviation below this"},
      {"rest_th_acc_m_s2", &Params::rest_th_acc_m_s2, "m/s²", 0.0, kUnbounded,
       "rest: accelerometer deviation below this"},
      {"rest_min_s", &Params::rest_min_s, "s", 0.0, kUnbounded, "rest: for at least this long"},
      {"rest_tau_s", &Params::rest_tau_s, "s", 0.0, kUnbounded, "rest detection low-pass"},
      {"mag_norm_th", &Params::mag_norm_th, "", 0.0, kUnbounded,
       "disturbed when the field norm is off by this fraction of the reference"},
      {"mag_dip_th_deg", &Params::mag_dip_th_deg, "°", 0.0, 180.0, "disturbed when the dip is off by more than this"},
      {"mag_current_tau_s", &Params::mag_current_tau_s, "s", 0.0, kUnbounded, "low-pass of the current norm and dip"},
      {"mag_ref_tau_s", &Params::mag_ref_tau_s, "s", 0.0, kUnbounded,
       "adaptation of the field reference while undisturbed"},
      {"mag_min_undisturbed_s", &Params::mag_min_undisturbed_s, "s", 0.0, kUnbounded,
       "undisturbed this long before the field is trusted again"},
      {"mag_new_s", &Params::mag_new_s, "s", 0.0, kUnbounded,
       "a steady new field seen this long during rotation becomes the reference"},
      {"mag_new_min_gyr_dps", &Params::mag_new_min_gyr_dps, "°/s", 0.0, kUnbounded,
       "rotation rate that counts towards a new field"},
      {"mag_max_reject_s", &Params::mag_max_reject_s, "s", 0.0, kUnbounded,
       "longest full magnetometer rejection; afterwards the gain is divided"},
      {"mag_reject_factor", &Params::mag_reject_factor, "", 0.0, kUnbounded,
       "gain divisor after the longest rejection"}};

  static Coeffs setup(const Params& p, double nominal_dt_s) noexcept;
  static void init(const Coeffs& c, State& s, const Quat& q_WS) noexcept;
  static void update(const Coeffs& c, State& s, const Vec3& gyr, const Vec3* acc, const Vec3* mag, double dt) noexcept;
  static Quat q_WS(const State& s) noexcept { return quat_about_z(s.delta) * s.q_inc * s.q_IS; }
  static void rotate_heading(State& s, double dpsi) noexcept { s.delta += dpsi; }
  static uint32_t flags(const State& s) noexcept {
    return (s.mag_disturbed ? kMagDisturbed : 0u) | (s.rest ? kRest : 0u) | (s.acc_rejected ? kAccRejected : 0u);
  }
  static Vec3 gyr_bias(const State& s) noexcept { return s.bias; }
};

}  // namespace hapticd::fusion

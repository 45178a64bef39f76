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

#include <vector>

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
  double mag_new_s = 20.0;             // a steady new field seen this long during rotation becomes the reference (s). Default 20
  double mag_new_min_gyr_dps = 20.0;   // rotation needed to count towards a new field (°/s). Default 20
  double mag_max_reject_s = 60.0;      // longest full rejection; after that the gain is divided (s). Default 60
  double mag_reject_factor = 2.0;      // gain divisor after the longest rejection. Default 2
  std::vector<ParamDef> defs();
};

class RobustFilter final : public OrientationFilter {
 public:
  RobustFilter(const RobustParams& p, double nominal_dt_s) noexcept;
  std::string_view name() const noexcept override { return "robust"; }

  double mag_ref_norm_uT() const noexcept { return ref_norm_; }
  double mag_ref_dip_rad() const noexcept { return ref_dip_; }

 private:
  void do_init(const Quat& q_WS) noexcept override;
  void do_update(const Vec3& gyr, const Vec3* acc, const Vec3* mag, double dt) noexcept override;
  Quat do_q_WS() const noexcept override;
  uint32_t do_flags() const noexcept override;
  Vec3 do_gyr_bias() const noexcept override { return bias_; }
  void do_rotate_heading(double dpsi) noexcept override { delta_ += dpsi; }

  void update_mag(const Vec3& mag, double dt_mag) noexcept;

  // Params → Coefficients (setup)
  RobustParams p_;
  double b0_, b1_, b2_, a1_, a2_;      // 2nd-order Butterworth low-pass for the accelerometer, tau_acc at the nominal rate
  double bias_clip_, rest_th_gyr2_, rest_th_acc2_, dip_th_;

  // State
  Quat q_IS_ = Quat::Identity(), q_inc_ = Quat::Identity();
  double delta_ = 0.0;
  Vec3 z1_ = Vec3::Zero(), z2_ = Vec3::Zero(), acc_lp_I_ = Vec3::Zero();
  bool acc_lp_init_ = false;
  Vec3 bias_ = Vec3::Zero();
  Vec3 rest_gyr_lp_ = Vec3::Zero(), rest_acc_lp_ = Vec3::Zero();
  bool rest_lp_init_ = false;
  double rest_t_ = 0.0;
  bool rest_ = false, acc_rejected_ = false;
  double acc_reject_t_ = 0.0;
  double cos_acc_reject_ = -2.0;
  double mag_dt_ = 0.0;                 // time since the previous field sample
  bool mag_init_ = false;
  double cur_norm_ = 0, cur_dip_ = 0, ref_norm_ = 0, ref_dip_ = 0, cand_norm_ = 0, cand_dip_ = 0;
  double undisturbed_t_ = 0, cand_t_ = 0, reject_t_ = 0;
  bool mag_disturbed_ = false;
  double k_mag_init_ = 1.0;             // 1/N for the first samples: fast start of the heading offset
};

}  // namespace hapticd::fusion

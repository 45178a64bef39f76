// madgwick: the gradient-descent MARG filter (S. Madgwick, A. Harrison, R. Vaidyanathan, ICORR 2011;
// internal report 2010), q̇ = ½ q ⊗ [0, ω] − β ∇f/‖∇f‖, with the objective
//   f_g = R(q)ᵀ [0 0 1] − â,   f_b = R(q)ᵀ [0 b_n b_u] − m̂,   b = horizontal/vertical norm of q ⊗ m̂ ⊗ q*
// written for ENU (the field reference on north = y instead of the report's x). The known bug of the
// published C code (it computes b_x, b_z where it means 2·b_x, 2·b_z, i.e. half the reference) does not
// arise: the reference b is used as it is, and m̂ is normalised before use. Real dt every tick.
// Slow magnetometer: the last field sample is carried along by the gyroscope between samples.
#pragma once

#include <vector>

#include "engine/fusion/filter.h"
#include "engine/fusion/held_field.h"
#include "engine/fusion/params.h"

namespace hapticd::fusion {

struct MadgwickParams {
  double beta = 0.06;         // gradient step gain (rad/s). Default 0.06
  double mag_hold_s = 0.5;    // longest gyro-carried magnetometer hold (s). Default 0.5
  std::vector<ParamDef> defs();
};

class MadgwickFilter final : public OrientationFilter {
 public:
  MadgwickFilter(const MadgwickParams& p, double nominal_dt_s) noexcept : OrientationFilter(nominal_dt_s), p_(p) {}
  std::string_view name() const noexcept override { return "madgwick"; }

 private:
  void do_init(const Quat& q_WS) noexcept override {
    q_ = q_WS;
    held_.forget();
  }
  void do_update(const Vec3& gyr, const Vec3* acc, const Vec3* mag, double dt) noexcept override;
  Quat do_q_WS() const noexcept override { return q_; }
  void do_rotate_heading(double dpsi) noexcept override { q_ = (quat_about_z(dpsi) * q_).normalized(); }

  MadgwickParams p_;
  Quat q_ = Quat::Identity();
  HeldField held_;  // last field sample, carried along by the gyroscope
};

}  // namespace hapticd::fusion

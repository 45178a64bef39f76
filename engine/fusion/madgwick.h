// madgwick: the gradient-descent MARG filter (S. Madgwick, A. Harrison, R. Vaidyanathan, ICORR 2011;
// internal report 2010), q̇ = ½ q ⊗ [0, ω] − β ∇f/‖∇f‖, with the objective
//   f_g = R(q)ᵀ [0 0 1] − â,   f_b = R(q)ᵀ [0 b_n b_u] − m̂,   b = horizontal/vertical norm of q ⊗ m̂ ⊗ q*
// written for ENU (the field reference on north = y instead of the report's x). The known bug of the
// published C code (it computes b_x, b_z where it means 2·b_x, 2·b_z, i.e. half the reference) does not
// arise: the reference b is used as it is, and m̂ is normalised before use. Real dt every tick.
// Slow magnetometer: the last field sample is carried along by the gyroscope between samples.
#pragma once

#include <string_view>

#include "engine/fusion/filter.h"
#include "engine/fusion/held_field.h"
#include "engine/fusion/params.h"

namespace hapticd::fusion {

struct MadgwickParams {
  double beta = 0.06;       // gradient step gain (rad/s). Default 0.06
  double mag_hold_s = 0.5;  // longest gyro-carried magnetometer hold (s). Default 0.5
};

struct MadgwickCoeffs {
  MadgwickParams p;
};

struct MadgwickState {
  Quat q = Quat::Identity();
  HeldField held;  // last field sample, carried along by the gyroscope
};

struct Madgwick {
  using Params = MadgwickParams;
  using Coeffs = MadgwickCoeffs;
  using State = MadgwickState;
  static constexpr std::string_view kName = "madgwick";
  static constexpr std::string_view kSummary = "gradient-descent MARG filter (Madgwick 2010/2011)";
  static constexpr ParamField<Params> kParams[] = {
      {"beta", &Params::beta, "rad/s", 0.0, kUnbounded, "gradient step gain"},
      {"mag_hold_s", &Params::mag_hold_s, "s", 0.0, kUnbounded, "longest gyro-carried magnetometer hold"}};

  static Coeffs setup(const Params& p, double /*nominal_dt_s*/) noexcept { return {p}; }
  static void init(const Coeffs& /*c*/, State& s, const Quat& q_WS) noexcept {
    s.q = q_WS;
    s.held.forget();
  }
  static void update(const Coeffs& c, State& s, const Vec3& gyr, const Vec3* acc, const Vec3* mag, double dt) noexcept;
  static Quat q_WS(const State& s) noexcept { return s.q; }
  static void rotate_heading(State& s, double dpsi) noexcept { s.q = (quat_about_z(dpsi) * s.q).normalized(); }
  static uint32_t flags(const State&) noexcept { return 0; }
  static Vec3 gyr_bias(const State&) noexcept { return Vec3::Zero(); }
};

}  // namespace hapticd::fusion

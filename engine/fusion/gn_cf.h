// gn-cf: the seed paper's filter. Gauss-Newton observation from acc+mag (gauss_newton.h) blended with the
// gyroscope strapdown in a quaternion complementary filter (Comotti 2011, QuaternionCF_V10_GN.m):
//   q_gyro = q̂ + ½ q̂ ⊗ [0, ω] dt, normalised
//   q̂     = K q_gyro + (1 − K) q_GN, normalised          (linear blend, after a sign check on q_GN)
// with the real dt of each tick. K follows from a time constant: K = tau / (tau + dt), which gives the
// report's K = 0.98 at 100 Hz for tau = 0.49 s and keeps the same behaviour at other rates; `k` fixes K.
// Slow magnetometer: between samples the last field is carried along by the gyroscope (m_S ← ΔRᵀ m_S),
// so every tick has an observation; after mag_hold_s without a sample only gravity is used.
#pragma once

#include <string_view>

#include "engine/fusion/filter.h"
#include "engine/fusion/held_field.h"
#include "engine/fusion/params.h"

namespace hapticd::fusion {

struct GnCfParams {
  double tau_s = 0.49;      // complementary time constant (s); K = tau/(tau+dt). Default 0.49 s (K=0.98 at 100 Hz)
  double k = 0.0;           // fixed blend gain K in (0,1); 0 = derive from tau_s. Default 0
  double iterations = 3;    // Gauss-Newton iterations per tick. Default 3
  double mag_hold_s = 0.5;  // longest time a magnetometer sample is carried by the gyroscope (s). Default 0.5
};

struct GnCfCoeffs {
  GnCfParams p;
  int iterations = 3;  // p.iterations as a count, clamped to 1…10
};

struct GnCfState {
  Quat q = Quat::Identity();
  HeldField held;  // last field sample, carried along by the gyroscope
  int warmup = 0;  // the first ticks take q_GN directly (the report: 2–5 samples)
};

struct GnCf {
  using Params = GnCfParams;
  using Coeffs = GnCfCoeffs;
  using State = GnCfState;
  static constexpr std::string_view kName = "gn-cf";
  static constexpr std::string_view kSummary = "Gauss-Newton + quaternion complementary filter (the seed paper's)";
  static constexpr ParamField<Params> kParams[] = {
      {"tau_s", &Params::tau_s, "s", 0.0, kUnbounded, "complementary time constant; K = tau/(tau+dt)"},
      {"k", &Params::k, "", 0.0, 1.0, "fixed blend gain K, used when in (0, 1); 0 = from tau_s"},
      {"iterations", &Params::iterations, "", 1.0, 10.0, "Gauss-Newton iterations per tick"},
      {"mag_hold_s", &Params::mag_hold_s, "s", 0.0, kUnbounded, "longest gyro-carried magnetometer hold"}};

  static Coeffs setup(const Params& p, double nominal_dt_s) noexcept;
  static void init(const Coeffs& c, State& s, const Quat& q_WS) noexcept;
  static void update(const Coeffs& c, State& s, const Vec3& gyr, const Vec3* acc, const Vec3* mag, double dt) noexcept;
  static Quat q_WS(const State& s) noexcept { return s.q; }
  static void rotate_heading(State& s, double dpsi) noexcept { s.q = (quat_about_z(dpsi) * s.q).normalized(); }
  static uint32_t flags(const State&) noexcept { return 0; }
  static Vec3 gyr_bias(const State&) noexcept { return Vec3::Zero(); }
};

}  // namespace hapticd::fusion

// gn-cf: the seed paper's filter. Gauss-Newton observation from acc+mag (gauss_newton.h) blended with the
// gyroscope strapdown in a quaternion complementary filter (Comotti 2011, QuaternionCF_V10_GN.m):
//   q_gyro = q̂ + ½ q̂ ⊗ [0, ω] dt, normalised
//   q̂     = K q_gyro + (1 − K) q_GN, normalised          (linear blend, after a sign check on q_GN)
// with the real dt of each tick. K follows from a time constant: K = tau / (tau + dt), which gives the
// report's K = 0.98 at 100 Hz for tau = 0.49 s and keeps the same behaviour at other rates; `k` fixes K.
// Slow magnetometer: between samples the last field is carried along by the gyroscope (m_S ← ΔRᵀ m_S),
// so every tick has an observation; after mag_hold_s without a sample only gravity is used.
#pragma once

#include <vector>

#include "engine/fusion/filter.h"
#include "engine/fusion/held_field.h"
#include "engine/fusion/params.h"

namespace hapticd::fusion {

struct GnCfParams {
  double tau_s = 0.49;        // complementary time constant (s); K = tau/(tau+dt). Default 0.49 s (K=0.98 at 100 Hz)
  double k = 0.0;             // fixed blend gain K in (0,1); 0 = derive from tau_s. Default 0
  double iterations = 3;      // Gauss-Newton iterations per tick. Default 3
  double mag_hold_s = 0.5;    // longest time a magnetometer sample is carried by the gyroscope (s). Default 0.5
  std::vector<ParamDef> defs();
};

class GnCfFilter final : public OrientationFilter {
 public:
  GnCfFilter(const GnCfParams& p, double nominal_dt_s) noexcept;
  std::string_view name() const noexcept override { return "gn-cf"; }

 private:
  void do_init(const Quat& q_WS) noexcept override;
  void do_update(const Vec3& gyr, const Vec3* acc, const Vec3* mag, double dt) noexcept override;
  Quat do_q_WS() const noexcept override { return q_; }
  void do_rotate_heading(double dpsi) noexcept override { q_ = (quat_about_z(dpsi) * q_).normalized(); }

  GnCfParams p_;
  int iterations_;
  Quat q_ = Quat::Identity();
  HeldField held_;             // last field sample, carried along by the gyroscope
  int warmup_ = 0;             // the first ticks take q_GN directly (the report: 2–5 samples)
};

}  // namespace hapticd::fusion

// What every orientation filter shares: gyroscope (rad/s), accelerometer (m/s²), optional magnetometer
// (µT) and the real time step in, q_WS (sensor → ENU world) out.
//
// A filter is a type with three parts, after VQF (Params / Coefficients / State): its Params (what a user
// sets, params.h) and the Coeffs derived from them once at setup belong to the Model; its State belongs to
// Data, as a plain value that can be copied, saved and restored. The type provides static functions
// (gn_cf.h is the smallest example):
//   setup(params, nominal_dt_s) → Coeffs      init(coeffs, state, q_WS)          q_WS(state)
//   update(coeffs, state, gyr, acc*, mag*, dt) rotate_heading(state, dpsi)      flags(state), gyr_bias(state)
// and guarded_update() below wraps every update the same way for all of them: a non-finite gyro is replaced
// by the last good one, other non-finite or zero inputs are treated as absent, a bad dt is replaced by the
// nominal one, a non-finite or degenerate result is replaced by the last good estimate and flagged; the
// filter starts from the first accelerometer (and magnetometer) sample, and its heading is aligned once
// when the first magnetometer sample arrives later. Everything here is noexcept and allocates nothing.
#pragma once

#include <algorithm>
#include <cstdint>

#include "engine/core/math.h"

namespace hapticd::fusion {

// Status bits of a filter after an update (FilterStatus::flags). Published with each sensor's state.
enum FilterFlag : uint32_t {
  kInitialised = 1u << 0,    // an accelerometer sample has been seen; q_WS is meaningful
  kHeadingValid = 1u << 1,   // a magnetometer sample has been used; heading is meaningful
  kMagDisturbed = 1u << 2,   // magnetic disturbance detected: magnetometer rejected or down-weighted
  kRest = 1u << 3,           // the sensor is at rest
  kAccRejected = 1u << 4,    // accelerometer ignored this tick (too far from 1 g)
  kRecovered = 1u << 5,      // the filter produced a non-finite result and was reset to the last good one
  kInputRejected = 1u << 6,  // an input of this tick was non-finite or dt was invalid
};

struct FilterStatus {
  uint32_t flags = 0;
  Vec3 gyr_bias_rad_s = Vec3::Zero();  // current gyroscope bias estimate (zero for filters without one)
};

// Largest step a filter integrates at once; longer gaps (missing samples) are clamped to this.
inline constexpr double kMaxFilterDt_s = 0.1;

// The state guarded_update keeps around every filter (Data).
struct FilterGuard {
  Quat q_WS = Quat::Identity();        // last good estimate, w ≥ 0: the filter's output
  Vec3 last_gyr_rad_s = Vec3::Zero();  // last finite gyro sample (stands in for a missing one)
  uint32_t flags = 0;                  // FilterFlag bits of the last update
};

// Orientation (sensor → ENU) from one accelerometer and, if given, one magnetometer sample.
// Without a magnetometer the heading is zero (sensor x axis projected onto east).
Quat quat_from_acc_mag(const Vec3& acc, const Vec3* mag) noexcept;

// Heading of the horizontal magnetic field seen by a sensor with orientation q_WS: the rotation about
// world z (rad) that would bring the field's horizontal part onto north.
double mag_heading_error(const Quat& q_WS, const Vec3& mag) noexcept;

// Rotation about world z by angle (rad).
inline Quat quat_about_z(double angle_rad) noexcept {
  return Quat(std::cos(0.5 * angle_rad), 0.0, 0.0, std::sin(0.5 * angle_rad));
}

// Strapdown step: q ⊗ exp(½ ω dt), normalised.
Quat integrate_gyro(const Quat& q, const Vec3& gyr_rad_s, double dt_s) noexcept;

// Usable vector input: finite and not zero.
inline bool usable_input(const Vec3& v) noexcept { return v.allFinite() && v.squaredNorm() > 1e-12; }

// One tick of filter F. mag_uT == nullptr means "no new magnetometer sample this tick" (slower
// magnetometer or a missed sample); a non-finite acc or gyro is treated as missing too.
template <class F>
void guarded_update(const typename F::Coeffs& c, double nominal_dt_s, FilterGuard& g, typename F::State& s,
                    const Vec3& gyr_rad_s, const Vec3& acc_m_s2, const Vec3* mag_uT, double dt_s) noexcept {
  uint32_t in_flags = 0;
  Vec3 gyr = gyr_rad_s;
  if (!gyr.allFinite()) {
    gyr = g.last_gyr_rad_s;  // a missing rate sample: the last good one is the best guess
    in_flags |= kInputRejected;
  } else {
    g.last_gyr_rad_s = gyr;
  }
  const bool acc_ok = usable_input(acc_m_s2);
  if (!acc_ok && !acc_m_s2.allFinite()) in_flags |= kInputRejected;
  const Vec3* mag = mag_uT;
  if (mag != nullptr && !usable_input(*mag)) {
    if (!mag->allFinite()) in_flags |= kInputRejected;
    mag = nullptr;
  }
  double dt = dt_s;
  if (!std::isfinite(dt) || dt <= 0.0) {
    dt = nominal_dt_s;
    in_flags |= kInputRejected;
  }
  dt = std::min(dt, kMaxFilterDt_s);

  if (!(g.flags & kInitialised)) {
    if (!acc_ok) {
      g.flags = in_flags;
      return;
    }
    g.q_WS = quat_from_acc_mag(acc_m_s2, mag);
    F::init(c, s, g.q_WS);
    g.flags = kInitialised | (mag != nullptr ? kHeadingValid : 0u) | in_flags;
    return;
  }
  if (!(g.flags & kHeadingValid) && mag != nullptr) {
    // First magnetometer sample after an accelerometer-only start: jump to the magnetic heading once.
    F::rotate_heading(s, mag_heading_error(F::q_WS(s), *mag));
    g.flags |= kHeadingValid;
  }

  F::update(c, s, gyr, acc_ok ? &acc_m_s2 : nullptr, mag, dt);

  Quat q = F::q_WS(s);
  uint32_t recovered = 0;
  const double n = q.norm();
  if (!q.coeffs().allFinite() || n < 0.5 || n > 1.5) {
    F::init(c, s, g.q_WS);
    q = g.q_WS;
    recovered = kRecovered;
  } else {
    q.normalize();
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // one hemisphere on output: w ≥ 0
    g.q_WS = q;
  }
  g.flags = (g.flags & (kInitialised | kHeadingValid)) | in_flags | recovered | F::flags(s);
}

// Turns the estimate of filter F about world z by dpsi (rad): a heading correction from outside the filter
// (the hand's joint constraints, engine/hand/heading_constraint.h). Ignored before initialisation or when
// not finite.
template <class F>
void guarded_rotate_heading(FilterGuard& g, typename F::State& s, double dpsi_rad) noexcept {
  if (!(g.flags & kInitialised) || !std::isfinite(dpsi_rad) || dpsi_rad == 0.0) return;
  F::rotate_heading(s, dpsi_rad);
  Quat q = F::q_WS(s);
  if (!all_finite(q) || !(q.norm() > 0.5)) return;
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // the output's convention: w ≥ 0
  g.q_WS = q;
}

}  // namespace hapticd::fusion

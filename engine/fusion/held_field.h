// The magnetometer runs slower than the gyroscope (HMC5883L 75 Hz beside 1 kHz) and misses samples:
// gn-cf, madgwick and ekf keep the last field sample, carried along by the gyroscope, and use it for at
// most mag_hold_s. One copy of that bookkeeping for the three.
#pragma once

#include "engine/fusion/filter.h"

namespace hapticd::fusion {

// Carry a sensor-frame vector along a gyroscope step: v_S(t+dt) = ΔRᵀ v_S(t).
inline Vec3 carry_vector(const Vec3& v_S, const Vec3& gyr_rad_s, double dt_s) noexcept {
  const Quat dq = integrate_gyro(Quat::Identity(), gyr_rad_s, dt_s);
  return dq.conjugate() * v_S;
}

class HeldField {
 public:
  // A new sample (mag non-null) replaces the held one; otherwise the held one is carried by the gyro.
  void update(const Vec3* mag_uT, const Vec3& gyr_rad_s, double dt_s) noexcept {
    if (mag_uT != nullptr) {
      mag_S_ = *mag_uT;
      age_s_ = 0.0;
    } else {
      mag_S_ = carry_vector(mag_S_, gyr_rad_s, dt_s);
      age_s_ += dt_s;
    }
  }
  // The held sample if it is at most hold_s old, else nullptr (no heading information).
  const Vec3* get(double hold_s) const noexcept { return age_s_ <= hold_s ? &mag_S_ : nullptr; }
  void forget() noexcept { age_s_ = 1e9; }

 private:
  Vec3 mag_S_ = Vec3::Zero();
  double age_s_ = 1e9;
};

}  // namespace hapticd::fusion

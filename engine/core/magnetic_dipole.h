// Field of a point magnetic dipole: the servo motors of the fingertip devices and magnetic objects.
// Shared by the simulated glove (which makes the disturbance) and the hand stage (which predicts and
// removes it), so both use one formula. Field in µT, positions in m, moments in A·m², one frame.
#pragma once

#include "engine/core/math.h"

namespace hapticd {

// µ0/(4π) in µT·m³/(A·m²): B[µT] = kDipoleConst_uT * (3 r̂(m·r̂) − m) / r³.
inline constexpr double kDipoleConst_uT = 1e-7 * 1e6;

// Field of a dipole of moment m at p_dipole, seen at p. Closer than r_min the distance is clamped (the
// real source is not a point; it also keeps the result finite).
inline Vec3 dipole_field_uT(const Vec3& m_Am2, const Vec3& p_dipole_m, const Vec3& p_m,
                            double r_min_m = 2e-3) noexcept {
  Vec3 r = p_m - p_dipole_m;
  double d = r.norm();
  if (d < r_min_m) {
    // keep the direction when there is one; otherwise look along the moment
    r = d > 0.0 ? Vec3(r * (r_min_m / d))
                : Vec3(m_Am2.norm() > 0.0 ? Vec3(m_Am2.normalized() * r_min_m) : Vec3(0, 0, r_min_m));
    d = r_min_m;
  }
  const Vec3 u = r / d;
  return kDipoleConst_uT * (3.0 * u * m_Am2.dot(u) - m_Am2) / (d * d * d);
}

}  // namespace hapticd

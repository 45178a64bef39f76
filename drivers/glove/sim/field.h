// Magnetic field seen by the glove: Earth's field, a static distortion of the room, and point
// dipoles (the fingertip devices' servo motors, fixed magnetic objects). Field in µT, positions in m,
// moments in A·m², everything in the world frame W (ENU, z up).
#pragma once

#include <array>

#include "engine/core/magnetic_dipole.h"
#include "engine/core/math.h"

namespace hapticd::glove::sim {

using hapticd::kDipoleConst_uT;

// Earth's field at a place. Defaults: Siena (43.3° N, 11.3° E), IGRF-13 for 2025 rounded:
// total intensity ≈ 47 µT, inclination ≈ 59° (down), declination ≈ 3° (east).
struct EarthField {
  double magnitude_uT = 47.0;
  double inclination_deg = 59.0;  // positive: field points below the horizon (northern hemisphere)
  double declination_deg = 3.0;   // positive: magnetic north east of geographic north

  // The field in ENU: horizontal part toward magnetic north, vertical part down for inclination > 0.
  Vec3 field_W_uT() const;
};

// Field of a point dipole of moment m_W at p_W_dipole, seen at p_W (engine/core/magnetic_dipole.h).
inline Vec3 dipole_field_W_uT(const Vec3& m_W_Am2, const Vec3& p_W_dipole, const Vec3& p_W,
                              double r_min_m = 2e-3) noexcept {
  return hapticd::dipole_field_uT(m_W_Am2, p_W_dipole, p_W, r_min_m);
}

// A magnetic object fixed in the room (a steel table leg, a loudspeaker): one dipole.
struct WorldDipole {
  Vec3 p_W_m = Vec3::Zero();
  Vec3 m_W_Am2 = Vec3::Zero();
};

inline constexpr int kMaxWorldDipoles = 4;

// The field of the room without the hand's own sources: Earth + uniform offset + fixed dipoles.
// A static field: calibrating the magnetometer in place removes it only where it is uniform.
struct RoomField {
  EarthField earth;
  Vec3 offset_W_uT = Vec3::Zero();
  std::array<WorldDipole, kMaxWorldDipoles> dipoles{};
  int dipole_count = 0;

  Vec3 field_W_uT(const Vec3& p_W) const;
};

}  // namespace hapticd::glove::sim

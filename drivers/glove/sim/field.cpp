#include "drivers/glove/sim/field.h"

#include <algorithm>
#include <cmath>

namespace hapticd::glove::sim {

Vec3 EarthField::field_W_uT() const {
  const double inc = deg_to_rad(inclination_deg);
  const double dec = deg_to_rad(declination_deg);
  const double h = magnitude_uT * std::cos(inc);
  // ENU: x east, y north. Declination rotates magnetic north toward east.
  return {h * std::sin(dec), h * std::cos(dec), -magnitude_uT * std::sin(inc)};
}

Vec3 RoomField::field_W_uT(const Vec3& p_W) const {
  Vec3 b = earth.field_W_uT() + offset_W_uT;
  const int n = std::min(dipole_count, kMaxWorldDipoles);
  for (int i = 0; i < n; ++i)
    b += dipole_field_W_uT(dipoles[static_cast<size_t>(i)].m_W_Am2, dipoles[static_cast<size_t>(i)].p_W_m, p_W);
  return b;
}

}  // namespace hapticd::glove::sim

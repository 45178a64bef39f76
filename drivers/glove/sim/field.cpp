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

Vec3 dipole_field_W_uT(const Vec3& m_W_Am2, const Vec3& p_W_dipole, const Vec3& p_W, double r_min_m) {
  Vec3 r = p_W - p_W_dipole;
  double d = r.norm();
  if (d < r_min_m) {
    // keep the direction when there is one; otherwise look along the moment
    r = d > 0.0 ? Vec3(r * (r_min_m / d)) : Vec3(m_W_Am2.norm() > 0.0 ? Vec3(m_W_Am2.normalized() * r_min_m) : Vec3(0, 0, r_min_m));
    d = r_min_m;
  }
  const Vec3 u = r / d;
  return kDipoleConst_uT * (3.0 * u * m_W_Am2.dot(u) - m_W_Am2) / (d * d * d);
}

Vec3 RoomField::field_W_uT(const Vec3& p_W) const {
  Vec3 b = earth.field_W_uT() + offset_W_uT;
  const int n = std::min(dipole_count, kMaxWorldDipoles);
  for (int i = 0; i < n; ++i) b += dipole_field_W_uT(dipoles[static_cast<size_t>(i)].m_W_Am2, dipoles[static_cast<size_t>(i)].p_W_m, p_W);
  return b;
}

}  // namespace hapticd::glove::sim

#include "engine/fusion/filter.h"

namespace hapticd::fusion {

Quat quat_from_acc_mag(const Vec3& acc, const Vec3* mag) noexcept {
  const Vec3 up = acc.normalized();
  // East = mag × up (the field points north and down); without a usable field, use the sensor x axis.
  Vec3 east = Vec3::UnitX() - up.x() * up;
  if (mag != nullptr) {
    const Vec3 e = mag->cross(up);
    if (e.norm() > 1e-6 * mag->norm()) east = e;
  }
  if (east.squaredNorm() < 1e-12) east = Vec3::UnitY().cross(up);
  east.normalize();
  const Vec3 north = up.cross(east);
  Mat3 R_WS;
  R_WS.row(0) = east;
  R_WS.row(1) = north;
  R_WS.row(2) = up;
  return Quat(R_WS).normalized();
}

double mag_heading_error(const Quat& q_WS, const Vec3& mag) noexcept {
  const Vec3 m_W = q_WS * mag;
  // Angle of the horizontal field from north, counter-clockwise positive (ENU): rotating the estimate by
  // this much about z brings the field onto north.
  return std::atan2(m_W.x(), m_W.y());
}

Quat integrate_gyro(const Quat& q, const Vec3& gyr_rad_s, double dt_s) noexcept {
  const double n = gyr_rad_s.norm();
  const double angle = n * dt_s;
  if (angle < 1e-12) return q;
  const double s = std::sin(0.5 * angle) / n;
  const Quat dq(std::cos(0.5 * angle), s * gyr_rad_s.x(), s * gyr_rad_s.y(), s * gyr_rad_s.z());
  return (q * dq).normalized();
}

}  // namespace hapticd::fusion

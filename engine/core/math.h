// Math types and conventions shared by every module.
//
// Frames: world W is ENU (x east, y north, z up), right-handed. Quaternions are Eigen's, built and
// printed scalar-first (w, x, y, z) at every edge (files, wire). Names follow monogram notation:
// q_WS is the orientation of sensor S in W (rotates S-coordinates into W), X_WP the pose of the palm
// P in W, p_W_tip a point in W, f_F a force expressed in fingertip frame F.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

namespace hapticd {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using Pose = Eigen::Isometry3d;

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kStandardGravity_m_s2 = 9.80665;

constexpr double deg_to_rad(double deg) { return deg * kRadPerDeg; }
constexpr double rad_to_deg(double rad) { return rad * kDegPerRad; }

// Scalar-first construction, the project's on-disk and on-wire order.
inline Quat quat_wxyz(double w, double x, double y, double z) { return Quat(w, x, y, z); }

// Angle (rad, in [0, pi]) of the rotation taking a to b; sign-invariant (q and -q are equal).
inline double quat_angle_between(const Quat& a, const Quat& b) {
  const double d = std::abs(a.dot(b)) / (a.norm() * b.norm());
  return 2.0 * std::acos(std::min(1.0, d));
}

inline bool all_finite(const Vec3& v) { return v.allFinite(); }
inline bool all_finite(const Quat& q) { return q.coeffs().allFinite(); }

}  // namespace hapticd

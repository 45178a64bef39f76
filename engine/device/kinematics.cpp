#include "engine/device/kinematics.h"

#include <algorithm>
#include <cmath>

#include "engine/device/skin.h"

namespace hapticd::device {

KinematicCoefficients make_kinematic_coefficients(const Geometry& g) {
  KinematicCoefficients k;
  for (int i = 0; i < 3; ++i) {
    const double phi = g.phi0_rad + i * (2.0 * kPi / 3.0);
    const auto u = static_cast<size_t>(i);
    k.a_F[u] = Vec3(g.r_static_m * std::cos(phi), g.r_static_m * std::sin(phi), 0.0);
    k.b_P[u] = Vec3(g.r_mobile_m * std::cos(phi), g.r_mobile_m * std::sin(phi), 0.0);
  }
  k.rest_length_m = wire_lengths(k, g, PlatformPose{});
  const double r = g.horn_radius_m, dc = g.horn_guide_m;
  k.horn_rest_span_m = std::sqrt(dc * dc + r * r - 2.0 * dc * r * std::cos(g.horn_rest_rad));
  return k;
}

Mat3 rotation_GF() noexcept {
  Mat3 r;
  r << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  return r;
}

Vec3 motor_position_G(const Geometry& g, int i) noexcept {
  const double phi = g.phi0_rad + i * (2.0 * kPi / 3.0);
  const Vec3 p_F(g.motor_radius_m * std::cos(phi), g.motor_radius_m * std::sin(phi), -g.motor_height_m);
  return g.p_GF_m + rotation_GF() * p_F;
}

Mat3 platform_rotation(const PlatformPose& q) noexcept {
  const double ca = std::cos(q.alpha_rad), sa = std::sin(q.alpha_rad);
  const double cb = std::cos(q.beta_rad), sb = std::sin(q.beta_rad);
  Mat3 rx, ry;
  rx << 1, 0, 0, 0, ca, -sa, 0, sa, ca;
  ry << cb, 0, sb, 0, 1, 0, -sb, 0, cb;
  return rx * ry;
}

Vec3 platform_normal(const PlatformPose& q) noexcept {
  const double ca = std::cos(q.alpha_rad), sa = std::sin(q.alpha_rad);
  const double cb = std::cos(q.beta_rad), sb = std::sin(q.beta_rad);
  return Vec3(sb, -sa * cb, ca * cb);
}

Wire3 wire_lengths(const KinematicCoefficients& k, const Geometry& g, const PlatformPose& q) noexcept {
  const Mat3 r = platform_rotation(q);
  const Vec3 p(0.0, 0.0, g.rest_height_m - q.d_m);
  Wire3 out{};
  for (size_t i = 0; i < 3; ++i) out[i] = (p + r * k.b_P[i] - k.a_F[i]).norm();
  return out;
}

bool forward_kinematics(const KinematicCoefficients& k, const Geometry& g, const Wire3& lengths_m, PlatformPose& pose,
                        const PlatformPose& guess, int max_iterations) noexcept {
  PlatformPose q = guess;
  for (int it = 0; it < max_iterations; ++it) {
    const double ca = std::cos(q.alpha_rad), sa = std::sin(q.alpha_rad);
    const double cb = std::cos(q.beta_rad), sb = std::sin(q.beta_rad);
    Mat3 rx, ry, drx, dry;
    rx << 1, 0, 0, 0, ca, -sa, 0, sa, ca;
    ry << cb, 0, sb, 0, 1, 0, -sb, 0, cb;
    drx << 0, 0, 0, 0, -sa, -ca, 0, ca, -sa;
    dry << -sb, 0, cb, 0, 0, 0, -cb, 0, -sb;
    const Mat3 r = rx * ry, r_a = drx * ry, r_b = rx * dry;
    const Vec3 p(0.0, 0.0, g.rest_height_m - q.d_m);
    Mat3 jac;
    Vec3 residual;
    for (int i = 0; i < 3; ++i) {
      const auto u = static_cast<size_t>(i);
      const Vec3 l = p + r * k.b_P[u] - k.a_F[u];
      const double len = l.norm();
      const Vec3 dir = l / len;
      residual(i) = len - lengths_m[u];
      jac(i, 0) = -dir.z();
      jac(i, 1) = dir.dot(r_a * k.b_P[u]);
      jac(i, 2) = dir.dot(r_b * k.b_P[u]);
    }
    if (!residual.allFinite()) break;
    if (residual.cwiseAbs().maxCoeff() < 1e-12) {
      pose = q;
      return true;
    }
    const Vec3 step = jac.inverse() * residual;
    q.d_m -= step(0);
    q.alpha_rad -= step(1);
    q.beta_rad -= step(2);
  }
  pose = q;
  return false;
}

bool length_to_angle(const KinematicCoefficients& k, const Geometry& g, int wire, double length_m,
                     double& angle_rad) noexcept {
  const double taken_in = k.rest_length_m[static_cast<size_t>(wire)] - length_m;
  if (g.actuation == Actuation::kSpool) {
    angle_rad = taken_in / g.spool_radius_m;
    return true;
  }
  // Horn: the wire from the horn tip to the guide lengthens by what the platform side shortens.
  const double r = g.horn_radius_m, dc = g.horn_guide_m;
  const double span = k.horn_rest_span_m + taken_in;
  double c = (dc * dc + r * r - span * span) / (2.0 * dc * r);
  const bool inside = c >= -1.0 && c <= 1.0;
  c = std::clamp(c, -1.0, 1.0);
  angle_rad = std::acos(c) - g.horn_rest_rad;
  return inside;
}

double angle_to_length(const KinematicCoefficients& k, const Geometry& g, int wire, double angle_rad) noexcept {
  const double rest = k.rest_length_m[static_cast<size_t>(wire)];
  if (g.actuation == Actuation::kSpool) return rest - g.spool_radius_m * angle_rad;
  const double r = g.horn_radius_m, dc = g.horn_guide_m;
  const double span = std::sqrt(dc * dc + r * r - 2.0 * dc * r * std::cos(g.horn_rest_rad + angle_rad));
  return rest - (span - k.horn_rest_span_m);
}

double angle_to_pulse_us(const ServoCalibration& c, double angle_rad) noexcept {
  return c.neutral_us + c.direction * c.us_per_deg * rad_to_deg(angle_rad);
}

double pulse_to_angle_rad(const ServoCalibration& c, double pulse_us) noexcept {
  return deg_to_rad((pulse_us - c.neutral_us) / (c.direction * c.us_per_deg));
}

PoseFromForce pose_from_force(const DeviceParams& p, const Vec3& f_F_N) noexcept {
  PoseFromForce out;
  const RenderParams& rp = p.render;
  double fm = f_F_N.norm();
  if (!(fm > 1e-12)) return out;
  if (fm > rp.f_max_N) {
    fm = rp.f_max_N;
    out.flags |= kPoseForceClamped;
  }
  // Wanted normal: −n along f, i.e. n = −f̂.
  const Vec3 m = -f_F_N / f_F_N.norm();
  const double tilt_wanted = std::acos(std::clamp(m.z(), -1.0, 1.0));
  const double cone = rp.tilt_max_rad * std::min(1.0, fm / rp.tilt_full_force_N);
  double tilt = tilt_wanted;
  if (tilt_wanted > cone) {
    tilt = cone;
    out.flags |= kPoseTiltClamped;
  }
  const double off = tilt_wanted - tilt;  // angle between f and the pad-facing normal
  if (off >= 0.5 * kPi) {
    out.flags |= kPoseNotRenderable;
    return out;
  }
  const double fn = fm * std::cos(off);
  const double horiz = std::hypot(m.x(), m.y());
  Vec3 n(0.0, 0.0, 1.0);
  if (horiz > 0.0) {
    const double s = std::sin(tilt) / horiz;
    n = Vec3(m.x() * s, m.y() * s, std::cos(tilt));
  }
  // n = (sin β, −sin α cos β, cos α cos β)
  out.pose.beta_rad = std::asin(std::clamp(n.x(), -1.0, 1.0));
  out.pose.alpha_rad = std::atan2(-n.y(), n.z());
  const double engage = rp.engage_force_N > 0.0 ? std::min(1.0, fn / rp.engage_force_N) : 1.0;
  out.pose.d_m = rp.contact_gap_m * engage + skin_indentation_m(p.skin, fn);
  out.f_normal_N = fn;
  return out;
}

}  // namespace hapticd::device

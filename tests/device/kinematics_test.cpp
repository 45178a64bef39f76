// 3-wire platform kinematics: hand-checked geometry cases, servo maps and the IK → FK round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "engine/device/kinematics.h"
#include "engine/device/skin.h"

namespace hapticd::device {
namespace {

struct Fixture {
  DeviceParams p;
  KinematicCoefficients k;
  explicit Fixture(DeviceParams params = {}) : p(std::move(params)), k(make_kinematic_coefficients(p.geometry)) {}
};

TEST(Kinematics, ZeroForceGivesRestLengths) {
  Fixture f;
  const PoseFromForce pf = pose_from_force(f.p, Vec3::Zero());
  EXPECT_EQ(pf.pose.d_m, 0.0);
  EXPECT_EQ(pf.pose.alpha_rad, 0.0);
  EXPECT_EQ(pf.pose.beta_rad, 0.0);
  const Wire3 l = wire_lengths(f.k, f.p.geometry, pf.pose);
  for (double li : l) EXPECT_NEAR(li, f.p.geometry.rest_height_m, 1e-15);  // r_s = r_m: vertical wires
}

TEST(Kinematics, RestLengthsWithUnequalRadii) {
  DeviceParams p;
  p.geometry.r_static_m = 0.012;
  p.geometry.r_mobile_m = 0.008;
  Fixture f(p);
  for (double li : f.k.rest_length_m) EXPECT_NEAR(li, std::hypot(0.020, 0.004), 1e-15);
}

TEST(Kinematics, PureNormalForceShortensWiresEqually) {
  Fixture f;
  const double force = 0.8;
  const PoseFromForce pf = pose_from_force(f.p, Vec3(0, 0, -force));
  EXPECT_NEAR(pf.f_normal_N, force, 1e-15);
  EXPECT_NEAR(pf.pose.alpha_rad, 0.0, 1e-15);
  EXPECT_NEAR(pf.pose.beta_rad, 0.0, 1e-15);
  const double delta = std::log1p(1000.0 * force / 300.0) / 1000.0;  // Serina defaults by hand
  EXPECT_NEAR(pf.pose.d_m, delta, 1e-15);
  const Wire3 l = wire_lengths(f.k, f.p.geometry, pf.pose);
  for (double li : l) EXPECT_NEAR(f.p.geometry.rest_height_m - li, delta, 1e-15);
}

TEST(Kinematics, ForceAwayFromThePadRendersNothing) {
  Fixture f;
  const PoseFromForce pf = pose_from_force(f.p, Vec3(0, 0, 0.5));
  EXPECT_EQ(pf.f_normal_N, 0.0);
  EXPECT_TRUE(pf.flags & kPoseNotRenderable);
  EXPECT_EQ(pf.pose.d_m, 0.0);
}

TEST(Kinematics, TiltTowardTheForce) {
  Fixture f;
  for (double psi_deg : {0.0, 45.0, 90.0, 135.0, 200.0, 300.0}) {
    const double psi = deg_to_rad(psi_deg);
    const Vec3 tangential(std::cos(psi), std::sin(psi), 0.0);
    const Vec3 force = 1.0 * (std::cos(deg_to_rad(20.0)) * Vec3(0, 0, -1) + std::sin(deg_to_rad(20.0)) * tangential);
    const PoseFromForce pf = pose_from_force(f.p, force);
    const Vec3 pad_normal = -platform_normal(pf.pose);  // the side that pushes on the pad
    // within the 30° cone: the pad-facing normal is exactly along the force
    EXPECT_NEAR((pad_normal - force.normalized()).norm(), 0.0, 1e-12) << psi_deg;
    EXPECT_NEAR(pf.f_normal_N, 1.0, 1e-12);
    EXPECT_EQ(pf.flags & kPoseTiltClamped, 0u);
    // the wire on the side the force points to is the longest (that edge sits lower, off the nail)
    const Wire3 l = wire_lengths(f.k, f.p.geometry, pf.pose);
    int longest = 0;
    double best = -1.0;
    for (int i = 0; i < 3; ++i) {
      const double phi = f.p.geometry.phi0_rad + i * 2.0 * kPi / 3.0;
      const double along = std::cos(phi - psi);
      if (along > best) {
        best = along;
        longest = i;
      }
    }
    for (int i = 0; i < 3; ++i) {
      if (i != longest) {
        EXPECT_GT(l[static_cast<size_t>(longest)], l[static_cast<size_t>(i)]) << psi_deg;
      }
    }
  }
}

TEST(Kinematics, TiltIsClampedTo30Degrees) {
  Fixture f;
  const Vec3 force(1.0, 0.0, -0.2);  // 79° from the pad normal
  const PoseFromForce pf = pose_from_force(f.p, force);
  const double tilt = std::acos(platform_normal(pf.pose).z());
  EXPECT_NEAR(tilt, deg_to_rad(30.0), 1e-12);
  EXPECT_TRUE(pf.flags & kPoseTiltClamped);
  // only the projection on the clamped normal is rendered
  EXPECT_NEAR(pf.f_normal_N, force.dot(-platform_normal(pf.pose)), 1e-12);
  EXPECT_LT(pf.f_normal_N, force.norm());
}

TEST(Kinematics, SmallForcesTiltLittle) {
  Fixture f;
  const PoseFromForce pf = pose_from_force(f.p, Vec3(0.01, 0.0, 0.0));  // tiny, purely tangential
  const double tilt = std::acos(platform_normal(pf.pose).z());
  EXPECT_NEAR(tilt, deg_to_rad(30.0) * 0.01 / 0.2, 1e-12);
}

TEST(Kinematics, ForceIsClampedToTheRatedMaximum) {
  Fixture f;
  const PoseFromForce pf = pose_from_force(f.p, Vec3(0, 0, -10.0));
  EXPECT_TRUE(pf.flags & kPoseForceClamped);
  EXPECT_NEAR(pf.f_normal_N, 1.5, 1e-15);
  EXPECT_NEAR(pf.pose.d_m, skin_indentation_m(f.p.skin, 1.5), 1e-15);
}

TEST(Kinematics, SmallAngleFormula) {
  Fixture f;  // r_s = r_m = r: L_i ≈ h0 − d + r(α sin φ_i − β cos φ_i)
  const PlatformPose q{0.001, 1e-4, -2e-4};
  const Wire3 l = wire_lengths(f.k, f.p.geometry, q);
  const double r = f.p.geometry.r_mobile_m;
  for (int i = 0; i < 3; ++i) {
    const double phi = f.p.geometry.phi0_rad + i * 2.0 * kPi / 3.0;
    const double approx = 0.020 - q.d_m + r * (q.alpha_rad * std::sin(phi) - q.beta_rad * std::cos(phi));
    EXPECT_NEAR(l[static_cast<size_t>(i)], approx, 1e-9);
  }
}

TEST(Kinematics, SpoolAngles) {
  Fixture f;
  double a = 0.0;
  ASSERT_TRUE(length_to_angle(f.k, f.p.geometry, 0, 0.020 - 0.001, a));
  EXPECT_NEAR(a, 0.001 / 0.005, 1e-15);  // 1 mm taken in on a 5 mm pulley
  EXPECT_NEAR(angle_to_length(f.k, f.p.geometry, 0, a), 0.019, 1e-15);
}

TEST(Kinematics, HornIsMonotonicAndInvertible) {
  DeviceParams p;
  p.geometry.actuation = Actuation::kHorn;
  Fixture f(p);
  double prev = -1e9;
  for (double taken = -0.006; taken <= 0.006; taken += 0.0005) {
    double a = 0.0;
    ASSERT_TRUE(length_to_angle(f.k, f.p.geometry, 1, 0.020 - taken, a)) << taken;
    EXPECT_GT(a, prev);  // more wire taken in → larger angle
    prev = a;
    EXPECT_NEAR(angle_to_length(f.k, f.p.geometry, 1, a), 0.020 - taken, 1e-12);
  }
  double a = 0.0;
  EXPECT_FALSE(length_to_angle(f.k, f.p.geometry, 1, 0.020 - 0.05, a));  // beyond the branch
  EXPECT_NEAR(a, kPi - p.geometry.horn_rest_rad, 1e-12);
}

TEST(Kinematics, PulseMapsInvert) {
  ServoCalibration c;
  c.direction = -1;
  c.us_per_deg = 11.0;
  c.neutral_us = 1490.0;
  EXPECT_NEAR(angle_to_pulse_us(c, deg_to_rad(10.0)), 1490.0 - 110.0, 1e-12);
  EXPECT_NEAR(pulse_to_angle_rad(c, angle_to_pulse_us(c, 0.3)), 0.3, 1e-15);
}

// IK → servo angles → pulses → angles → wire lengths → FK pose → wire lengths, over the workspace.
double round_trip_max_error_m(const DeviceParams& p, int samples, double* max_pose_error, int* used) {
  const KinematicCoefficients k = make_kinematic_coefficients(p.geometry);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d_dist(0.0, 0.003), tilt(0.0, deg_to_rad(30.0)), az(-kPi, kPi);
  double worst = 0.0, worst_pose = 0.0;
  for (int n = 0; n < samples; ++n) {
    const double t = tilt(rng), psi = az(rng);
    const Vec3 normal(std::sin(t) * std::cos(psi), std::sin(t) * std::sin(psi), std::cos(t));
    PlatformPose q;
    q.d_m = d_dist(rng);
    q.beta_rad = std::asin(normal.x());
    q.alpha_rad = std::atan2(-normal.y(), normal.z());
    const Wire3 l = wire_lengths(k, p.geometry, q);
    Wire3 angles{};
    bool reachable = true;
    for (int i = 0; i < 3; ++i) {
      const auto u = static_cast<size_t>(i);
      reachable = length_to_angle(k, p.geometry, i, l[u], angles[u]) && reachable;
      reachable = reachable && std::abs(angles[u]) <= deg_to_rad(p.servo.range_deg);
    }
    if (!reachable) continue;  // outside the servos' travel: the stage clamps, nothing to invert
    ++*used;
    Wire3 back{};
    for (int i = 0; i < 3; ++i) {
      const auto u = static_cast<size_t>(i);
      const double angle = angles[u];
      const double us = angle_to_pulse_us(p.calibration[u], angle);
      back[u] = angle_to_length(k, p.geometry, i, pulse_to_angle_rad(p.calibration[u], us));
    }
    PlatformPose fk;
    EXPECT_TRUE(forward_kinematics(k, p.geometry, back, fk));
    const Wire3 l2 = wire_lengths(k, p.geometry, fk);
    for (size_t i = 0; i < 3; ++i) worst = std::max(worst, std::abs(l2[i] - l[i]));
    worst_pose = std::max({worst_pose, std::abs(fk.d_m - q.d_m), std::abs(fk.alpha_rad - q.alpha_rad) * 0.01,
                           std::abs(fk.beta_rad - q.beta_rad) * 0.01});
  }
  *max_pose_error = worst_pose;
  return worst;
}

TEST(Kinematics, IkFkRoundTripWithin1um) {
  DeviceParams spool;
  DeviceParams horn;
  horn.geometry.actuation = Actuation::kHorn;
  DeviceParams slanted;
  slanted.geometry.r_static_m = 0.013;
  slanted.geometry.r_mobile_m = 0.009;
  slanted.geometry.phi0_rad = deg_to_rad(-30.0);
  for (const DeviceParams* p : {&spool, &horn, &slanted}) {
    double pose_err = 0.0;
    int used = 0;
    const double err = round_trip_max_error_m(*p, 4000, &pose_err, &used);
    std::printf(
        "IK->FK round trip (%s, r_s %.0f mm, r_m %.0f mm, %d reachable poses of 4000): max wire-length "
        "error %.3g m, max pose error %.3g (m, or rad x 10 mm)\n",
        p->geometry.actuation == Actuation::kSpool ? "spool" : "horn", p->geometry.r_static_m * 1e3,
        p->geometry.r_mobile_m * 1e3, used, err, pose_err);
    EXPECT_GT(used, 1000);
    EXPECT_LT(err, 1e-6);
    EXPECT_LT(pose_err, 1e-6);
  }
}

}  // namespace
}  // namespace hapticd::device

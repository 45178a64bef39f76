// The hand's forward kinematics (engine/hand/kinematics.cpp, quaternion chain) against an independent
// formulation: Denavit–Hartenberg products of 4×4 homogeneous matrices per joint, built here from the
// joint conventions of engine/hand/README.md and hand_model.h (segment x along the bone, z dorsal;
// flexion a positive rotation about the segment's +y; abduction about the base's +z on a right hand,
// −z on a left; 2-DoF joint R = Ry(flexion)·Rz(±abduction)). Random joint angles within Table I limits,
// every digit, both hands, to 1e-9 m and 1e-9 rad; and the OpenXR joint axes (−Z along the bone, +Y dorsal).
// (The left hand as the mirror of the right: kinematics_test.cpp.)
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <random>
#include <sstream>

#include "engine/hand/hand_model.h"
#include "engine/hand/kinematics.h"

namespace hapticd::hand {
namespace {

constexpr double kTolM = 1e-9;
constexpr double kTolRad = 1e-9;
constexpr double kHalfPi = 1.5707963267948966;

using Mat4 = Eigen::Matrix4d;

// Classic DH link: Rz(θ)·Tz(d)·Tx(a)·Rx(α).
Mat4 dh(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha), sa = std::sin(alpha);
  Mat4 A;
  A << ct, -st * ca, st * sa, a * ct,  //
      st, ct * ca, -ct * sa, a * st,   //
      0.0, sa, ca, d,                  //
      0.0, 0.0, 0.0, 1.0;
  return A;
}

Mat4 rot_x(double phi) {
  Mat4 T = Mat4::Identity();
  T(1, 1) = std::cos(phi);
  T(1, 2) = -std::sin(phi);
  T(2, 1) = std::sin(phi);
  T(2, 2) = std::cos(phi);
  return T;
}

// The frames of one digit from the DH chain, in the palm frame P.
struct DhDigit {
  std::array<Eigen::Vector3d, 4> origin;  // base joint, middle joint, distal joint, fingertip
  std::array<Eigen::Matrix3d, 3> R_PG;    // the three segments' axes
};

// Joint axes: DH frame i−1's z. The digit base B (p_P_base, q_PB from the model's geometry) is turned
// by C = Rx(−90°) so that z_DH = B's y, the flexion axis. Then
//   link 1: θ = flexion_base, α = +90°  (z becomes B's z, the abduction axis)
//   link 2: θ = ±abduction, a = L0, α = −90°  (z back to the segment's y)
//   link 3: θ = flexion_middle, a = L1;  link 4: θ = flexion_distal, a = L2.
// A segment's axes are those of the DH frame at its distal end times C⁻¹.
DhDigit dh_digit(const DigitGeometry& g, const JointAngles& q, Finger f, double abduction_sign) {
  Mat4 X_PB = Mat4::Identity();
  X_PB.topLeftCorner<3, 3>() = g.q_PB.toRotationMatrix();
  X_PB.topRightCorner<3, 1>() = g.p_P_base;
  const Mat4 C = rot_x(-kHalfPi);
  const Mat4 F0 = X_PB * C;
  const Mat4 F1 = F0 * dh(q(f, Dof::kBaseFlexion), 0.0, 0.0, kHalfPi);
  const Mat4 F2 = F1 * dh(abduction_sign * q(f, Dof::kBaseAbduction), 0.0, g.length_m[0], -kHalfPi);
  const Mat4 F3 = F2 * dh(q(f, Dof::kMiddleFlexion), 0.0, g.length_m[1], 0.0);
  const Mat4 F4 = F3 * dh(q(f, Dof::kDistalFlexion), 0.0, g.length_m[2], 0.0);
  const Eigen::Matrix3d C_inv = C.topLeftCorner<3, 3>().transpose();
  DhDigit out;
  out.origin = {F0.topRightCorner<3, 1>(), F2.topRightCorner<3, 1>(), F3.topRightCorner<3, 1>(),
                F4.topRightCorner<3, 1>()};
  out.R_PG = {F2.topLeftCorner<3, 3>() * C_inv, F3.topLeftCorner<3, 3>() * C_inv, F4.topLeftCorner<3, 3>() * C_inv};
  return out;
}

// Rotation angle between two rotations, accurate near zero: ‖Ra − Rb‖_F / √2 = 2·sin(θ/2).
double angle_between(const Eigen::Matrix3d& Ra, const Eigen::Matrix3d& Rb) { return (Ra - Rb).norm() / std::sqrt(2.0); }

JointAngles random_angles(const HandModel& m, std::mt19937_64& rng) {
  JointAngles q;
  for (size_t j = 0; j < static_cast<size_t>(kNumJoints); ++j) {
    q.rad[j] = std::uniform_real_distribution<double>(m.limits[j].lo, m.limits[j].hi)(rng);
  }
  return q;
}

HandModel model(HandSide side) {
  HandParams p;
  p.side = side;
  return make_hand_model(p);
}

class KinematicsDh : public ::testing::TestWithParam<HandSide> {};

TEST_P(KinematicsDh, MatchesDenavitHartenbergProductsOnEveryDigit) {
  const HandModel m = model(GetParam());
  const double abduction_sign = GetParam() == HandSide::kRight ? 1.0 : -1.0;  // from the docs, not the model
  std::mt19937_64 rng(GetParam() == HandSide::kRight ? 11 : 12);
  HandPose pose;
  double worst_m = 0.0, worst_rad = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const JointAngles q = trial == 0 ? JointAngles{} : random_angles(m, rng);
    forward_kinematics(m, q, pose);
    for (int fi = 0; fi < kNumFingers; ++fi) {
      const auto f = static_cast<Finger>(fi);
      const DhDigit d = dh_digit(m.digits[static_cast<size_t>(fi)], q, f, abduction_sign);
      for (int k = 0; k < kSegmentsPerDigit; ++k) {
        const Pose& X = pose.X_PG[static_cast<size_t>(segment_index(f, k))];
        const double e_p = (X.translation() - d.origin[static_cast<size_t>(k)]).norm();
        const double e_r = angle_between(X.linear(), d.R_PG[static_cast<size_t>(k)]);
        EXPECT_LE(e_p, kTolM) << "digit " << fi << " segment " << k << " trial " << trial;
        EXPECT_LE(e_r, kTolRad) << "digit " << fi << " segment " << k << " trial " << trial;
        worst_m = std::max(worst_m, e_p);
        worst_rad = std::max(worst_rad, e_r);
      }
      const Pose& X_tip = pose.X_P_tip[static_cast<size_t>(fi)];
      EXPECT_LE((X_tip.translation() - d.origin[3]).norm(), kTolM) << "digit " << fi << " trial " << trial;
      EXPECT_LE(angle_between(X_tip.linear(), d.R_PG[2]), kTolRad) << "digit " << fi << " trial " << trial;
      EXPECT_LE((fingertip_P(m, q, f) - d.origin[3]).norm(), kTolM) << "digit " << fi << " trial " << trial;
    }
  }
  std::ostringstream worst;
  worst << worst_m << " m, " << worst_rad << " rad";
  RecordProperty("worst_error", worst.str());
}

// OpenXR joints of the moving segments and the tips: at the DH origins, −Z toward the next DH origin
// (along the bone), +Y the segment's dorsal z, X = Y × Z.
TEST_P(KinematicsDh, OpenXrJointAxesFollowTheBones) {
  const HandModel m = model(GetParam());
  const double abduction_sign = GetParam() == HandSide::kRight ? 1.0 : -1.0;
  std::mt19937_64 rng(21);
  HandPose pose;
  for (int trial = 0; trial < 100; ++trial) {
    const JointAngles q = random_angles(m, rng);
    forward_kinematics(m, q, pose);
    for (int fi = 0; fi < kNumFingers; ++fi) {
      const auto f = static_cast<Finger>(fi);
      const DhDigit d = dh_digit(m.digits[static_cast<size_t>(fi)], q, f, abduction_sign);
      const int x0 = xr_first_joint(f) + (f == Finger::kThumb ? 0 : 1);  // skip a finger's fixed metacarpal
      for (int k = 0; k <= kSegmentsPerDigit; ++k) {
        const Pose& X = pose.X_P_xr[static_cast<size_t>(x0 + k)];
        const size_t seg = static_cast<size_t>(std::min(k, kSegmentsPerDigit - 1));
        const Eigen::Vector3d bone = k < kSegmentsPerDigit
                                         ? (d.origin[static_cast<size_t>(k + 1)] - d.origin[static_cast<size_t>(k)])
                                         : Eigen::Vector3d(d.R_PG[seg].col(0));  // the tip: the distal bone's axis
        Eigen::Matrix3d R_expected;
        R_expected.col(2) = -bone.normalized();
        R_expected.col(1) = d.R_PG[seg].col(2);
        R_expected.col(0) = R_expected.col(1).cross(R_expected.col(2));
        EXPECT_LE((X.translation() - d.origin[static_cast<size_t>(k)]).norm(), kTolM) << xr_joint_name(x0 + k);
        EXPECT_LE(angle_between(X.linear(), R_expected), kTolRad) << xr_joint_name(x0 + k);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BothHands, KinematicsDh, ::testing::Values(HandSide::kRight, HandSide::kLeft),
                         [](const auto& p) { return p.param == HandSide::kRight ? "Right" : "Left"; });

}  // namespace
}  // namespace hapticd::hand

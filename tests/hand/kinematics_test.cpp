#include "engine/hand/kinematics.h"

#include <gtest/gtest.h>

#include <random>

namespace hapticd::hand {
namespace {

constexpr double kTol = 1e-12;

void expect_vec_near(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR((a - b).norm(), 0.0, tol) << "a=" << a.transpose() << " b=" << b.transpose();
}

HandModel model(HandSide side) {
  HandParams p;
  p.side = side;
  return make_hand_model(p);
}

TEST(Kinematics, ZeroPoseFingersStraightAlongPalmX) {
  const HandModel m = model(HandSide::kRight);
  HandPose pose;
  forward_kinematics(m, JointAngles{}, pose);
  for (int f = 1; f < kNumFingers; ++f) {
    const auto& d = m.digits[static_cast<size_t>(f)];
    const double L = d.length_m[0] + d.length_m[1] + d.length_m[2];
    expect_vec_near(pose.X_P_tip[static_cast<size_t>(f)].translation(), d.p_P_base + Vec3(L, 0, 0), kTol);
    const int s1 = segment_index(static_cast<Finger>(f), 1);
    expect_vec_near(pose.X_PG[static_cast<size_t>(s1)].translation(), d.p_P_base + Vec3(d.length_m[0], 0, 0), kTol);
  }
  // Middle fingertip at the hand length (the default geometry is built so).
  EXPECT_NEAR(pose.X_P_tip[2].translation().x(), 0.190, 0.002);
}

TEST(Kinematics, HandComputedIndexPoses) {
  const HandModel m = model(HandSide::kRight);
  const auto& d = m.digits[1];
  const double L0 = d.length_m[0], L1 = d.length_m[1], L2 = d.length_m[2];
  HandPose pose;
  JointAngles q;
  // MCP flexed 90°: the whole finger points palmar (−z).
  q(Finger::kIndex, Dof::kBaseFlexion) = kPi / 2;
  forward_kinematics(m, q, pose);
  expect_vec_near(pose.X_P_tip[1].translation(), d.p_P_base + Vec3(0, 0, -(L0 + L1 + L2)), kTol);
  // PIP flexed 90°, MCP straight.
  q = {};
  q(Finger::kIndex, Dof::kMiddleFlexion) = kPi / 2;
  forward_kinematics(m, q, pose);
  expect_vec_near(pose.X_P_tip[1].translation(), d.p_P_base + Vec3(L0, 0, -(L1 + L2)), kTol);
  // Intermediate segment axes: x → −z_P, z → +x_P.
  const Mat3 R = pose.X_PG[static_cast<size_t>(segment_index(Finger::kIndex, 1))].linear();
  expect_vec_near(R.col(0), -Vec3::UnitZ(), kTol);
  expect_vec_near(R.col(2), Vec3::UnitX(), kTol);
  // MCP flexion 30°, PIP 60°, DIP 45°.
  q = {};
  const double a = deg_to_rad(30), b = deg_to_rad(60), c = deg_to_rad(45);
  q(Finger::kIndex, Dof::kBaseFlexion) = a;
  q(Finger::kIndex, Dof::kMiddleFlexion) = b;
  q(Finger::kIndex, Dof::kDistalFlexion) = c;
  forward_kinematics(m, q, pose);
  const Vec3 expect = d.p_P_base + Vec3(L0 * std::cos(a) + L1 * std::cos(a + b) + L2 * std::cos(a + b + c), 0,
                                        -(L0 * std::sin(a) + L1 * std::sin(a + b) + L2 * std::sin(a + b + c)));
  expect_vec_near(pose.X_P_tip[1].translation(), expect, kTol);
  // Abduction 20° toward the thumb (radial = +y on the right hand).
  q = {};
  q(Finger::kIndex, Dof::kBaseAbduction) = deg_to_rad(20);
  forward_kinematics(m, q, pose);
  const double L = L0 + L1 + L2;
  expect_vec_near(pose.X_P_tip[1].translation(),
                  d.p_P_base + L * Vec3(std::cos(deg_to_rad(20)), std::sin(deg_to_rad(20)), 0), kTol);
}

TEST(Kinematics, LeftHandAbductionIsRadialToo) {
  const HandModel m = model(HandSide::kLeft);
  const auto& d = m.digits[1];
  EXPECT_LT(d.p_P_base.y(), 0.0);  // left hand: the index lies at −y
  JointAngles q;
  q(Finger::kIndex, Dof::kBaseAbduction) = deg_to_rad(20);
  HandPose pose;
  forward_kinematics(m, q, pose);
  const double L = d.length_m[0] + d.length_m[1] + d.length_m[2];
  expect_vec_near(pose.X_P_tip[1].translation(),
                  d.p_P_base + L * Vec3(std::cos(deg_to_rad(20)), -std::sin(deg_to_rad(20)), 0), kTol);
}

TEST(Kinematics, LeftHandIsTheMirrorOfTheRight) {
  const HandModel R = model(HandSide::kRight), L = model(HandSide::kLeft);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 1.2);
  const Mat3 M = Vec3(1, -1, 1).asDiagonal();
  for (int trial = 0; trial < 20; ++trial) {
    JointAngles q;
    for (double& v : q.rad) v = u(rng);
    HandPose pr, pl;
    forward_kinematics(R, q, pr);
    forward_kinematics(L, q, pl);
    for (size_t s = 0; s < kNumSegments; ++s) {
      expect_vec_near(pl.X_PG[s].translation(), M * pr.X_PG[s].translation(), 1e-12);
      EXPECT_NEAR((pl.X_PG[s].linear() - M * pr.X_PG[s].linear() * M).norm(), 0.0, 1e-12);
    }
  }
}

TEST(Kinematics, WorldIsPalmPoseTimesPalmFrame) {
  const HandModel m = model(HandSide::kRight);
  Pose X_WP = Pose::Identity();
  X_WP.linear() = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  X_WP.translation() = Vec3(0.3, -0.2, 1.1);
  JointAngles q;
  q(Finger::kThumb, Dof::kBaseFlexion) = 0.4;
  q(Finger::kRing, Dof::kMiddleFlexion) = 1.0;
  HandPose pose;
  forward_kinematics(m, q, X_WP, pose);
  for (size_t f = 0; f < kNumFingers; ++f) {
    expect_vec_near(pose.p_W_tip[f], X_WP * pose.X_P_tip[f].translation(), 1e-12);
  }
  expect_vec_near(pose.X_W_xr[kXrWrist].translation(), X_WP.translation(), 1e-12);
}

TEST(Kinematics, OpenXrJointsFollowTheConvention) {
  const HandModel m = model(HandSide::kRight);
  JointAngles q;
  q(Finger::kIndex, Dof::kBaseFlexion) = 0.5;
  q(Finger::kIndex, Dof::kMiddleFlexion) = 0.8;
  HandPose pose;
  forward_kinematics(m, q, pose);
  EXPECT_EQ(xr_joint_name(10), "index_tip");
  EXPECT_EQ(xr_joint_name(25), "little_tip");
  EXPECT_EQ(xr_first_joint(Finger::kLittle), 21);
  // Index proximal joint sits at the MCP; its −Z points along the proximal phalanx, +Y dorsal.
  const Pose& J = pose.X_P_xr[7];
  const Pose& G = pose.X_PG[static_cast<size_t>(segment_index(Finger::kIndex, 0))];
  expect_vec_near(J.translation(), m.digits[1].p_P_base, 1e-12);
  expect_vec_near(-J.linear().col(2), G.linear().col(0), 1e-12);
  expect_vec_near(J.linear().col(1), G.linear().col(2), 1e-12);
  EXPECT_NEAR(J.linear().determinant(), 1.0, 1e-12);
  expect_vec_near(pose.X_P_xr[10].translation(), pose.X_P_tip[1].translation(), 1e-12);
  expect_vec_near(pose.X_P_xr[6].translation(), m.digits[1].p_P_cmc, 1e-12);
  expect_vec_near(pose.X_P_xr[kXrThumbMetacarpal].translation(), m.digits[0].p_P_base, 1e-12);
  for (int j = 0; j < kNumXrJoints; ++j) {
    EXPECT_GT(pose.xr_radius_m[static_cast<size_t>(j)], 0.004);
    EXPECT_LT(pose.xr_radius_m[static_cast<size_t>(j)], 0.035);
  }
}

TEST(Kinematics, FingertipShortcutMatchesFullChain) {
  const HandModel m = model(HandSide::kLeft);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 1.3);
  for (int t = 0; t < 10; ++t) {
    JointAngles q;
    for (double& v : q.rad) v = u(rng);
    HandPose pose;
    forward_kinematics(m, q, pose);
    for (int f = 0; f < kNumFingers; ++f) {
      expect_vec_near(fingertip_P(m, q, static_cast<Finger>(f)), pose.X_P_tip[static_cast<size_t>(f)].translation(),
                      1e-12);
    }
  }
}

TEST(Kinematics, SegmentKinematicsGivesForwardKinematicsSegmentsBitForBit) {
  // the simulated glove's cheaper call must not change the simulated hand by a single bit
  const HandModel m = model(HandSide::kRight);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.3, 1.3);
  Pose X_WP = Pose::Identity();
  X_WP.linear() = Eigen::AngleAxisd(-1.1, Vec3(0.3, 1, 0.2).normalized()).toRotationMatrix();
  X_WP.translation() = Vec3(-0.1, 0.4, 0.9);
  for (int t = 0; t < 10; ++t) {
    JointAngles q;
    for (double& v : q.rad) v = u(rng);
    HandPose full, segments;
    forward_kinematics(m, q, X_WP, full);
    segment_kinematics(m, q, X_WP, segments);
    for (size_t s = 0; s < kNumSegments; ++s) {
      EXPECT_TRUE(full.X_PG[s].matrix() == segments.X_PG[s].matrix()) << "segment " << s;
      EXPECT_TRUE(full.X_WG[s].matrix() == segments.X_WG[s].matrix()) << "segment " << s;
    }
    for (size_t f = 0; f < kNumFingers; ++f) {
      EXPECT_TRUE(full.X_W_tip[f].matrix() == segments.X_W_tip[f].matrix()) << "finger " << f;
      EXPECT_TRUE(full.p_W_tip[f] == segments.p_W_tip[f]) << "finger " << f;
    }
  }
}

}  // namespace
}  // namespace hapticd::hand

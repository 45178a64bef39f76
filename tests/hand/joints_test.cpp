#include "engine/hand/joints.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/support/alloc_counter.h"

namespace hapticd::hand {
namespace {

// Random joint angles inside Table I that obey the couplings the model applies.
JointAngles random_pose(const HandModel& m, std::mt19937& rng) {
  JointAngles q;
  for (size_t j = 0; j < kNumJoints; ++j) {
    std::uniform_real_distribution<double> u(m.limits[j].lo * 0.95, m.limits[j].hi * 0.95);
    q.rad[j] = u(rng);
  }
  for (int f = 1; f < kNumFingers; ++f) {  // keep DIP = 0.88·PIP within the DIP limit
    auto F = static_cast<Finger>(f);
    q(F, Dof::kMiddleFlexion) = std::min(q(F, Dof::kMiddleFlexion), deg_to_rad(100));
  }
  apply_couplings(m, q);
  return q;
}

Quat random_quat(std::mt19937& rng, double max_angle) {
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> a(-max_angle, max_angle);
  return Quat(Eigen::AngleAxisd(a(rng), Vec3(n(rng), n(rng), n(rng)).normalized()));
}

class JointExtraction : public ::testing::TestWithParam<std::tuple<HandSide, LayoutId>> {};

TEST_P(JointExtraction, RecoversExactAnglesWithin0p01Degrees) {
  HandParams p;
  p.side = std::get<0>(GetParam());
  p.layout = std::get<1>(GetParam());
  HandModel m = make_hand_model(p);
  std::mt19937 rng(11);
  for (int i = 0; i < m.layout.count; ++i) {  // arbitrary (known) mounts
    m.layout.sensors[static_cast<size_t>(i)].X_GS.linear() = random_quat(rng, 0.5).toRotationMatrix();
  }
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const JointAngles truth = random_pose(m, rng);
    const Quat q_WP = random_quat(rng, kPi);
    std::array<Quat, kMaxSensors> q_WS{};
    ideal_sensor_orientations(m, truth, q_WP, q_WS.data());
    JointAngles est;
    Quat q_WP_est;
    JointDiagnostics diag;
    estimate_joints(m, q_WS.data(), est, q_WP_est, diag);
    EXPECT_LT(quat_angle_between(q_WP, q_WP_est), 1e-6);  // acos resolution
    EXPECT_EQ(diag.clamped_mask, 0u);
    EXPECT_LT(diag.max_twist_rad, 1e-6);
    for (size_t j = 0; j < kNumJoints; ++j) {
      if (!m.joint_sensed[j] && !(j % 4 == 3 && m.joint_sensed[j - 1])) continue;  // unsensed digit
      worst = std::max(worst, std::abs(rad_to_deg(est.rad[j] - truth.rad[j])));
    }
  }
  EXPECT_LT(worst, 0.01);
}

INSTANTIATE_TEST_SUITE_P(BothHandsAllLayouts, JointExtraction,
                         ::testing::Combine(::testing::Values(HandSide::kRight, HandSide::kLeft),
                                            ::testing::Values(LayoutId::kPaper12, LayoutId::kDevices11,
                                                              LayoutId::kPrototype6, LayoutId::kPrototype5)));

TEST(JointEstimation, TwistIsDiscardedAndReported) {
  const HandModel m = make_hand_model({});
  JointAngles truth;
  truth(Finger::kIndex, Dof::kBaseFlexion) = 0.5;
  std::array<Quat, kMaxSensors> q_WS{};
  ideal_sensor_orientations(m, truth, Quat::Identity(), q_WS.data());
  // twist the index proximal sensor 10° about the bone
  const int s = m.layout.sensor_of_segment[static_cast<size_t>(segment_index(Finger::kIndex, 0))];
  const Quat twist(Eigen::AngleAxisd(deg_to_rad(10), Vec3::UnitX()));
  q_WS[static_cast<size_t>(s)] = q_WS[static_cast<size_t>(s)] * twist;
  JointAngles est;
  Quat q_WP;
  JointDiagnostics diag;
  estimate_joints(m, q_WS.data(), est, q_WP, diag);
  EXPECT_NEAR(est(Finger::kIndex, Dof::kBaseFlexion), 0.5, 1e-9);
  EXPECT_NEAR(est(Finger::kIndex, Dof::kBaseAbduction), 0.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(diag.twist_rad[static_cast<size_t>(joint_index(Finger::kIndex, Dof::kBaseFlexion))]), 10.0,
              1e-6);
  // the intermediate phalanx now sits twisted relative to the proximal: off-axis rotation on the PIP
  EXPECT_NEAR(rad_to_deg(diag.twist_rad[static_cast<size_t>(joint_index(Finger::kIndex, Dof::kMiddleFlexion))]), 10.0,
              1e-6);
}

TEST(JointEstimation, ClampsToTableIAndReports) {
  const HandModel m = make_hand_model({});
  JointAngles truth;
  truth(Finger::kIndex, Dof::kMiddleFlexion) = deg_to_rad(-20);  // PIP hyperextension: limit is 0
  truth(Finger::kMiddle, Dof::kBaseAbduction) = deg_to_rad(35);  // limit ±22.5
  std::array<Quat, kMaxSensors> q_WS{};
  ideal_sensor_orientations(m, truth, Quat::Identity(), q_WS.data());
  HandData data;
  hand_step(m, data, q_WS.data());
  EXPECT_NEAR(data.q(Finger::kIndex, Dof::kMiddleFlexion), 0.0, 1e-12);
  EXPECT_NEAR(rad_to_deg(data.q(Finger::kMiddle, Dof::kBaseAbduction)), 22.5, 1e-9);
  EXPECT_EQ(data.diag.clamped_mask, (1u << joint_index(Finger::kIndex, Dof::kMiddleFlexion)) |
                                        (1u << joint_index(Finger::kMiddle, Dof::kBaseAbduction)));
  EXPECT_NEAR(data.q(Finger::kIndex, Dof::kDistalFlexion), 0.0, 1e-12);  // coupled to the limited PIP
}

TEST(JointEstimation, CouplingsAppliedToUnsensedJoints) {
  HandParams p;
  p.layout = LayoutId::kDevices11;
  const HandModel m = make_hand_model(p);
  JointAngles truth;
  truth(Finger::kThumb, Dof::kMiddleFlexion) = 0.6;
  truth(Finger::kThumb, Dof::kDistalFlexion) = 1.2;  // the glove cannot see this
  truth(Finger::kRing, Dof::kMiddleFlexion) = 1.0;
  std::array<Quat, kMaxSensors> q_WS{};
  ideal_sensor_orientations(m, truth, Quat::Identity(), q_WS.data());
  HandData data;
  hand_step(m, data, q_WS.data());
  EXPECT_NEAR(data.q(Finger::kThumb, Dof::kDistalFlexion), 0.77 * 0.6, 1e-9);
  EXPECT_NEAR(data.q(Finger::kRing, Dof::kDistalFlexion), 0.88 * 1.0, 1e-9);
}

TEST(HandStep, FingertipsInWorldAndNoAllocation) {
  const HandModel m = make_hand_model({});
  std::mt19937 rng(5);
  HandData data;
  data.p_W_wrist = Vec3(0.1, 0.2, 0.9);
  const JointAngles truth = random_pose(m, rng);
  const Quat q_WP = random_quat(rng, 2.0);
  std::array<Quat, kMaxSensors> q_WS{};
  ideal_sensor_orientations(m, truth, q_WP, q_WS.data());
  HandPose ref;
  Pose X_WP = Pose::Identity();
  X_WP.linear() = q_WP.toRotationMatrix();
  X_WP.translation() = data.p_W_wrist;
  forward_kinematics(m, truth, X_WP, ref);
  {
    test::AllocCounter counter;
    for (int i = 0; i < 100; ++i) hand_step(m, data, q_WS.data());
    EXPECT_EQ(counter.allocations(), 0u);
  }
  for (size_t f = 0; f < kNumFingers; ++f) EXPECT_LT((data.pose.p_W_tip[f] - ref.p_W_tip[f]).norm(), 1e-9);
}

TEST(HandStep, Deterministic) {
  const HandModel m = make_hand_model({});
  std::mt19937 rng(9);
  std::array<Quat, kMaxSensors> q_WS{};
  for (auto& q : q_WS) q = random_quat(rng, kPi);
  HandData a, b;
  hand_step(m, a, q_WS.data());
  hand_step(m, b, q_WS.data());
  EXPECT_EQ(a.q.rad, b.q.rad);
  for (size_t f = 0; f < kNumFingers; ++f) EXPECT_EQ(a.pose.p_W_tip[f], b.pose.p_W_tip[f]);
}

}  // namespace
}  // namespace hapticd::hand

// The joint-constraint heading correction: exact orientations satisfy every joint; a heading error of a
// finger sensor is measured with the right sign and size where the joint observes it, and not where it
// cannot; fed back, the corrections bring a disturbed hand back to the truth.
#include "engine/hand/heading_constraint.h"

#include <gtest/gtest.h>

#include <random>

#include "engine/hand/joints.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::hand {
namespace {

Quat about_z(double a) { return Quat(Eigen::AngleAxisd(a, Vec3::UnitZ())); }

JointAngles random_pose(const HandModel& m, std::mt19937& rng) {
  JointAngles q;
  for (size_t j = 0; j < kNumJoints; ++j) {
    std::uniform_real_distribution<double> u(m.limits[j].lo * 0.9, m.limits[j].hi * 0.9);
    q.rad[j] = u(rng);
  }
  apply_couplings(m, q);
  return q;
}

HandModel model(HandSide side, LayoutId layout) {
  HandParams p;
  p.side = side;
  p.layout = layout;
  return make_hand_model(p);
}

class HeadingConstraint : public ::testing::TestWithParam<std::tuple<HandSide, LayoutId>> {};

TEST_P(HeadingConstraint, ExactOrientationsNeedNoFix) {
  const HandModel m = model(std::get<0>(GetParam()), std::get<1>(GetParam()));
  std::mt19937 rng(3);
  std::array<Quat, kMaxSensors> q_WS{};
  std::array<HeadingFix, kMaxSensors> fix{};
  for (int trial = 0; trial < 50; ++trial) {
    const JointAngles q = random_pose(m, rng);
    const Quat q_WP = Quat(Eigen::AngleAxisd(1.0 + trial, Vec3(0.3, -0.5, 0.8).normalized()));
    ideal_sensor_orientations(m, q, q_WP, q_WS.data());
    joint_heading_fixes(m, q_WS.data(), fix.data());
    for (int i = 0; i < m.layout.count; ++i)
      EXPECT_NEAR(fix[static_cast<size_t>(i)].dpsi_rad, 0.0, 1e-9) << "sensor " << i;
  }
}

TEST_P(HeadingConstraint, MeasuresAHeadingErrorOfEachFingerSensor) {
  const HandModel m = model(std::get<0>(GetParam()), std::get<1>(GetParam()));
  std::mt19937 rng(5);
  std::array<Quat, kMaxSensors> q_true{}, q_WS{};
  std::array<HeadingFix, kMaxSensors> fix{};
  const double err = deg_to_rad(3.0);
  int observed = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const JointAngles q = random_pose(m, rng);
    // palm pitched and rolled so that the joints' axes are not vertical
    const Quat q_WP = Quat(Eigen::AngleAxisd(0.7, Vec3::UnitY())) * Quat(Eigen::AngleAxisd(0.5, Vec3::UnitX()));
    ideal_sensor_orientations(m, q, q_WP, q_true.data());
    for (int i = 1; i < m.layout.count; ++i) {
      q_WS = q_true;
      q_WS[static_cast<size_t>(i)] = about_z(err) * q_true[static_cast<size_t>(i)];
      joint_heading_fixes(m, q_WS.data(), fix.data());
      const HeadingFix& f = fix[static_cast<size_t>(i)];
      if (f.observability < 0.2) continue;
      ++observed;
      EXPECT_NEAR(f.dpsi_rad, -err, 0.15 * err) << "sensor " << i << " trial " << trial;
    }
  }
  EXPECT_GT(observed, 20 * (m.layout.count - 1) / 2);  // most sensors, most poses
}

INSTANTIATE_TEST_SUITE_P(BothHands, HeadingConstraint,
                         ::testing::Combine(::testing::Values(HandSide::kRight, HandSide::kLeft),
                                            ::testing::Values(LayoutId::kPaper12, LayoutId::kDevices11,
                                                              LayoutId::kPrototype5)));

TEST(HeadingConstraint, NotObservableWhenTheAxisIsVertical) {
  // flat palm, straight finger: the MCP's no-twist axis (the finger's z) is vertical, so a heading
  // error of the proximal sensor changes nothing the joint constrains
  const HandModel m = model(HandSide::kRight, LayoutId::kPaper12);
  std::array<Quat, kMaxSensors> q_WS{};
  std::array<HeadingFix, kMaxSensors> fix{};
  ideal_sensor_orientations(m, JointAngles{}, Quat::Identity(), q_WS.data());
  const int prox = m.layout.sensor_of_segment[static_cast<size_t>(segment_index(Finger::kIndex, 0))];
  q_WS[static_cast<size_t>(prox)] = about_z(0.05) * q_WS[static_cast<size_t>(prox)];
  joint_heading_fixes(m, q_WS.data(), fix.data());
  EXPECT_LT(fix[static_cast<size_t>(prox)].observability, 1e-6);
  std::array<double, kMaxSensors> step{};
  joint_heading_steps(m, q_WS.data(), 1e-3, 0.1, step.data());
  EXPECT_EQ(step[static_cast<size_t>(prox)], 0.0);
}

TEST(HeadingConstraint, FedBackTheStepsRemoveHeadingErrorsOfARotatingHand) {
  // the grasp of Exp. 3 held while the palm turns: every joint observes its heading at some point
  const HandModel m = model(HandSide::kRight, LayoutId::kDevices11);
  std::mt19937 rng(9);
  const JointAngles q = random_pose(m, rng);
  std::array<double, kMaxSensors> err{};
  std::normal_distribution<double> n(0.0, deg_to_rad(8.0));
  for (int i = 1; i < m.layout.count; ++i) err[static_cast<size_t>(i)] = n(rng);
  std::array<Quat, kMaxSensors> q_true{}, q_WS{};
  std::array<double, kMaxSensors> step{};
  test::AllocCounter allocs;
  for (int k = 0; k < 20000; ++k) {  // 20 s at 1 kHz, tau 0.5 s
    const double t = 1e-3 * k;
    const Quat q_WP = Quat(Eigen::AngleAxisd(0.9 * t, Vec3(0.2, 1.0, 0.4).normalized())) *
                      Quat(Eigen::AngleAxisd(0.6 * std::sin(0.7 * t), Vec3::UnitX()));
    ideal_sensor_orientations(m, q, q_WP, q_true.data());
    for (int i = 0; i < m.layout.count; ++i)
      q_WS[static_cast<size_t>(i)] = about_z(err[static_cast<size_t>(i)]) * q_true[static_cast<size_t>(i)];
    joint_heading_steps(m, q_WS.data(), 1e-3, 0.5, step.data());
    for (int i = 0; i < m.layout.count; ++i) err[static_cast<size_t>(i)] += step[static_cast<size_t>(i)];
  }
  EXPECT_EQ(allocs.allocations(), 0u);
  for (int i = 1; i < m.layout.count; ++i)
    EXPECT_LT(std::abs(rad_to_deg(err[static_cast<size_t>(i)])), 0.1) << "sensor " << i;
}

TEST(HeadingConstraint, OnByDefaultOnlyWithDevices) {
  EXPECT_GT(default_joint_heading_tau_s(LayoutId::kDevices11), 0.0);
  EXPECT_GT(default_joint_heading_tau_s(LayoutId::kPrototype5), 0.0);
  EXPECT_EQ(default_joint_heading_tau_s(LayoutId::kPaper12), 0.0);
  EXPECT_EQ(default_joint_heading_tau_s(LayoutId::kPrototype6), 0.0);
}

}  // namespace
}  // namespace hapticd::hand

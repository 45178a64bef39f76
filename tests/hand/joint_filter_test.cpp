// The joint filter of `filter: hand` (engine/hand/joint_filter.h), on exact kinematics: the joints come
// from the gyroscopes and gravity whatever the finger filters' headings (which a device's motor bends);
// a vertical hinge is flagged singular and carried by the gyroscopes; a hinge child's mount error is
// learnt from motion; the step allocates nothing.
#include "engine/hand/joint_filter.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/hand/joints.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::hand {
namespace {

constexpr double kDt = 1e-3;

Quat about(const Vec3& axis, double a) { return Quat(Eigen::AngleAxisd(a, axis.normalized())); }

// The rotation vector of a unit quaternion: what a gyroscope integrates over the step.
Vec3 rotation_vector(const Quat& q) {
  const Eigen::AngleAxisd aa(q.w() < 0.0 ? Quat(-q.w(), -q.x(), -q.y(), -q.z()) : q);
  return aa.angle() * aa.axis();
}

HandModel model(LayoutId layout) {
  HandParams p;
  p.layout = layout;
  return make_hand_model(p);
}

// A grasp (every joint at `fraction` of its range from straight toward its upper limit).
JointAngles grasp(const HandModel& m, double fraction) {
  JointAngles q;
  for (size_t j = 0; j < kNumJoints; ++j) q.rad[j] = fraction * 0.6 * m.limits[j].hi;
  apply_couplings(m, q);
  return q;
}

// Exact sensors of a moving hand: orientations and the gyroscope's rotation over each step.
struct ExactGlove {
  const HandModel& truth;
  std::array<Quat, kMaxSensors> q_WS{}, q_prev{};
  std::array<Vec3, kMaxSensors> w_S{};
  bool first = true;

  void at(const JointAngles& q, const Quat& q_WP) {
    ideal_sensor_orientations(truth, q, q_WP, q_WS.data());
    for (int i = 0; i < truth.layout.count; ++i) {
      const auto ii = static_cast<size_t>(i);
      w_S[ii] = first ? Vec3::Zero() : rotation_vector(q_prev[ii].conjugate() * q_WS[ii]);
      q_prev[ii] = q_WS[ii];
    }
    first = false;
  }
};

// The trial: the grasp opens and closes (0.5 Hz) while the palm turns about a tilted axis (0.3 Hz, ±40°).
void trial(double t, const HandModel& m, JointAngles& q, Quat& q_WP) {
  q = grasp(m, 0.5 - 0.5 * std::cos(2.0 * kPi * 0.5 * t));
  q_WP = about(Vec3(1.0, 0.4, 0.2), deg_to_rad(40.0) * std::sin(2.0 * kPi * 0.3 * t)) * about(Vec3::UnitZ(), 0.7);
}

double max_sensed_error_deg(const JointFilterState& st, const JointAngles& truth) {
  double e = 0.0;
  for (int j = 0; j < kNumJoints; ++j)
    if (st.sensed_joint_mask >> j & 1u)
      e = std::max(e, std::abs(st.q.rad[static_cast<size_t>(j)] - truth.rad[static_cast<size_t>(j)]));
  return rad_to_deg(e);
}

class JointFilter : public ::testing::TestWithParam<LayoutId> {};

TEST_P(JointFilter, JointsFollowTheTruthWhateverTheFingerHeadings) {
  const HandModel m = model(GetParam());
  ExactGlove glove{m};
  JointFilterParams p = joint_filter_params(m.layout.id);
  p.reference_tau_s = 0.0;  // the mechanism alone: the orientations (headings wrong) never pulled on
  JointFilterState st;
  double worst_deg = 0.0, worst_orientation_deg = 0.0;
  for (int k = 0; k <= 6000; ++k) {
    const double t = k * kDt;
    JointAngles q;
    Quat q_WP;
    trial(t, m, q, q_WP);
    glove.at(q, q_WP);
    // what disturbed finger magnetometers do to the filters: each finger sensor's heading off by up to 25°
    std::array<Quat, kMaxSensors> q_WS = glove.q_WS;
    for (int i = 1; i < m.layout.count; ++i)
      q_WS[static_cast<size_t>(i)] = about(Vec3::UnitZ(), deg_to_rad(25.0) * std::sin(0.7 * t + i)) * q_WS[i];
    joint_filter_step(m, p, q_WS.data(), glove.w_S.data(), 0u, kDt, st);
    if (t < 1.0) continue;  // the start: from gravity alone, then settled
    worst_deg = std::max(worst_deg, max_sensed_error_deg(st, q));
    JointFilterState orientation = st;
    orientation.q = st.q_orientation;
    worst_orientation_deg = std::max(worst_orientation_deg, max_sensed_error_deg(orientation, q));
  }
  EXPECT_NE(st.sensed_joint_mask, 0u);
  EXPECT_LT(worst_deg, 0.5) << "joints from gyroscopes and gravity";
  EXPECT_GT(worst_orientation_deg, 5.0) << "the joints of the disturbed orientations, for comparison";
}

TEST_P(JointFilter, AVerticalHingeIsSingularAndHeldOnTheGyroscopes) {
  const HandModel m = model(GetParam());
  ExactGlove glove{m};
  JointFilterState st;
  const JointFilterParams p = joint_filter_params(m.layout.id);
  // palm rolled 90°: the fingers' hinge axes (segment y) point up; then the fingers flex about them
  const Quat q_WP = about(Vec3::UnitX(), -kPi / 2);
  JointAngles q{};
  for (int k = 0; k <= 2000; ++k) {
    q = JointAngles{};
    for (int f = 1; f < kNumFingers; ++f)
      q(static_cast<Finger>(f), Dof::kMiddleFlexion) = deg_to_rad(40.0) * std::min(1.0, k * kDt);
    glove.at(q, q_WP);
    joint_filter_step(m, p, glove.q_WS.data(), glove.w_S.data(), 0u, kDt, st);
  }
  int singular = 0;
  for (int i = 1; i < m.layout.count; ++i) {
    const int seg = m.layout.sensors[static_cast<size_t>(i)].segment;
    const bool finger_hinge = seg > kSegmentsPerDigit && (seg - 1) % kSegmentsPerDigit == 1;  // a PIP's child
    if (!finger_hinge) continue;
    EXPECT_NE(st.singular_mask >> i & 1u, 0u) << "sensor " << i;
    const auto F = static_cast<Finger>((seg - 1) / kSegmentsPerDigit);
    EXPECT_NEAR(rad_to_deg(st.q(F, Dof::kMiddleFlexion)), 40.0, 0.1) << "carried by the gyroscopes";
    ++singular;
  }
  EXPECT_GT(singular, 0);
}

TEST_P(JointFilter, AHingeChildsMountErrorIsLearntFromMotion) {
  const HandModel truth = model(GetParam());
  // the calibrated model: one finger's middle sensor mounted 4° off about the segment's z (a misplacement
  // the zero pose cannot see: at the flat pose it is a turn about gravity)
  HandModel m = truth;
  const int s = m.layout.sensor_of_segment[static_cast<size_t>(segment_index(Finger::kIndex, 1))];
  ASSERT_GE(s, 0);
  const double eps = deg_to_rad(4.0);
  Pose& X_GS = m.layout.sensors[static_cast<size_t>(s)].X_GS;
  X_GS.linear() = (about(Vec3::UnitZ(), eps) * Quat(X_GS.linear())).toRotationMatrix();
  auto run = [&](double axis_tau_s, JointFilterState& st) {
    ExactGlove glove{truth};
    JointFilterParams p = joint_filter_params(m.layout.id);
    p.axis_tau_s = axis_tau_s;
    double worst = 0.0;
    for (int k = 0; k <= 30000; ++k) {
      JointAngles q;
      Quat q_WP;
      trial(k * kDt, truth, q, q_WP);
      glove.at(q, q_WP);
      joint_filter_step(m, p, glove.q_WS.data(), glove.w_S.data(), 0u, kDt, st);
      if (k >= 25000)
        worst = std::max(worst, rad_to_deg(std::abs(st.q(Finger::kIndex, Dof::kMiddleFlexion) -
                                                    q(Finger::kIndex, Dof::kMiddleFlexion))));
    }
    return worst;
  };
  JointFilterState learnt, fixed;
  const double with_learning = run(JointFilterParams{}.axis_tau_s, learnt);
  const double without = run(1e12, fixed);
  EXPECT_LT(rad_to_deg(quat_angle_between(learnt.q_axis[static_cast<size_t>(s)], about(Vec3::UnitZ(), eps))), 1.0)
      << "the learnt turn undoes the mount error";
  EXPECT_LT(with_learning, 0.5 * without) << "last 5 s, index PIP: " << with_learning << "° against " << without << "°";
}

TEST_P(JointFilter, StepAllocatesNothing) {
  const HandModel m = model(GetParam());
  ExactGlove glove{m};
  JointFilterState st;
  const JointFilterParams p = joint_filter_params(m.layout.id);
  const test::AllocCounter counter;
  for (int k = 0; k < 200; ++k) {
    JointAngles q;
    Quat q_WP;
    trial(k * kDt, m, q, q_WP);
    glove.at(q, q_WP);
    joint_filter_step(m, p, glove.q_WS.data(), glove.w_S.data(), ~0u, kDt, st);
  }
  EXPECT_EQ(counter.allocations(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Layouts, JointFilter,
                         ::testing::Values(LayoutId::kPaper12, LayoutId::kDevices11, LayoutId::kPrototype5),
                         [](const auto& layout) {
                           std::string n(layout_name(layout.param));
                           std::erase(n, '-');
                           return n;
                         });

TEST(JointFilterParams, FollowsCleanFieldsOnlyWhereTheFingersCarryNoDevice) {
  EXPECT_TRUE(joint_filter_params(LayoutId::kPaper12).follow_clean);
  EXPECT_TRUE(joint_filter_params(LayoutId::kPrototype6).follow_clean);
  EXPECT_FALSE(joint_filter_params(LayoutId::kDevices11).follow_clean);
  EXPECT_FALSE(joint_filter_params(LayoutId::kPrototype5).follow_clean);
}

}  // namespace
}  // namespace hapticd::hand

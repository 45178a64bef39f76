// The hand-level estimator of `filter: hand` (engine/hand/mag_free.h): the joint constraints bring a
// finger's heading back to the truth while its magnetometer is disturbed (and refused); a vertical hinge
// axis is flagged singular and holds; a clean field is used again after clean_min_s; the step allocates
// nothing. The name `hand` is a filter of the registry.
#include "engine/hand/mag_free.h"

#include <gtest/gtest.h>

#include "engine/fusion/registry.h"
#include "engine/hand/joints.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::hand {
namespace {

Quat about_z(double a) { return Quat(Eigen::AngleAxisd(a, Vec3::UnitZ())); }
const Vec3 kEarth_W_uT(0.0, 20.0, -45.0);  // ENU, northern hemisphere

HandModel model(LayoutId layout) {
  HandParams p;
  p.layout = layout;
  return make_hand_model(p);
}

// A grasp (every joint at 60 % of its range): the base joints observe the heading (not near straight).
JointAngles bent(const HandModel& m) {
  JointAngles q;
  for (size_t j = 0; j < kNumJoints; ++j) q.rad[j] = m.limits[j].lo + 0.6 * (m.limits[j].hi - m.limits[j].lo);
  apply_couplings(m, q);
  return q;
}

// Each sensor's field in its frame: the earth's, plus disturbance_uT (W) on the sensors of `disturbed`.
void fields(const HandModel& m, const Quat* q_WS_true, uint32_t disturbed, const Vec3& disturbance_W_uT, Vec3* B_S) {
  for (int i = 0; i < m.layout.count; ++i) {
    const Vec3 B_W = kEarth_W_uT + ((disturbed >> i & 1u) != 0 ? disturbance_W_uT : Vec3::Zero());
    B_S[i] = q_WS_true[i].conjugate() * B_W;
  }
}

class MagFree : public ::testing::TestWithParam<LayoutId> {};

TEST_P(MagFree, HingeConstraintRecoversTheRelativeHeadingWithDisturbedFingerMagnetometers) {
  const HandModel m = model(GetParam());
  std::array<Quat, kMaxSensors> q_true{}, q_WS{};
  // palm turned, pitched and rolled: no joint axis vertical
  const Quat q_WP = Quat(Eigen::AngleAxisd(0.4, Vec3::UnitZ())) * Quat(Eigen::AngleAxisd(0.5, Vec3::UnitY())) *
                    Quat(Eigen::AngleAxisd(0.3, Vec3::UnitX()));
  ideal_sensor_orientations(m, bent(m), q_WP, q_true.data());
  // what a disturbed finger magnetometer does to its filter: a heading error (10°, alternating sign)
  const uint32_t fingers = ((1u << m.layout.count) - 1u) & ~1u;
  for (int i = 0; i < m.layout.count; ++i)
    q_WS[static_cast<size_t>(i)] = i == 0 ? q_true[0] : about_z(deg_to_rad(i % 2 ? 10.0 : -10.0)) * q_true[i];
  std::array<Vec3, kMaxSensors> B_S;
  B_S.fill(Vec3::Zero());
  fields(m, q_true.data(), fingers, Vec3(15.0, -10.0, 5.0), B_S.data());
  MagFreeState st;
  std::array<double, kMaxSensors> step{};
  const double dt = 1e-3;
  for (int k = 0; k < 2000; ++k) {
    mag_free_step(m, MagFreeParams{}, q_WS.data(), B_S.data(), true, dt, st, step.data());
    for (int i = 0; i < m.layout.count; ++i) q_WS[static_cast<size_t>(i)] = about_z(step[i]) * q_WS[i];
  }
  EXPECT_EQ(st.mag_used_mask, 1u) << "only the palm's field is clean";
  EXPECT_EQ(st.singular_mask, 0u) << "every joint observes the heading in this pose";
  for (int i = 1; i < m.layout.count; ++i)
    EXPECT_LT(rad_to_deg(quat_angle_between(q_WS[i], q_true[i])), 0.2) << "sensor " << i;
}

TEST_P(MagFree, VerticalHingeAxisIsSingularAndHolds) {
  const HandModel m = model(GetParam());
  std::array<Quat, kMaxSensors> q_true{}, q_WS{};
  JointAngles q{};  // straight fingers, palm rolled 90°: the fingers' hinges (segment y axes) point up
  ideal_sensor_orientations(m, q, Quat(Eigen::AngleAxisd(-kPi / 2, Vec3::UnitX())), q_true.data());
  for (int i = 0; i < m.layout.count; ++i) q_WS[static_cast<size_t>(i)] = about_z(i == 0 ? 0.0 : 0.1) * q_true[i];
  std::array<Vec3, kMaxSensors> B_S;
  B_S.fill(Vec3::Zero());
  fields(m, q_true.data(), 0, Vec3::Zero(), B_S.data());
  MagFreeState st;
  std::array<double, kMaxSensors> step{};
  mag_free_step(m, MagFreeParams{}, q_WS.data(), B_S.data(), true, 1e-3, st, step.data());
  int singular = 0;
  for (int i = 1; i < m.layout.count; ++i) {
    const int seg = m.layout.sensors[static_cast<size_t>(i)].segment;
    const bool finger_hinge = seg > kSegmentsPerDigit && (seg - 1) % kSegmentsPerDigit != 0;  // not the thumb's
    if (!finger_hinge) continue;
    EXPECT_NE(st.singular_mask >> i & 1u, 0u) << "sensor " << i;
    EXPECT_EQ(step[static_cast<size_t>(i)], 0.0) << "held, not corrected";
    ++singular;
  }
  EXPECT_GT(singular, 0);
}

TEST_P(MagFree, CleanFingerFieldIsUsedAfterItsWaitAndADisturbedOneIsNot) {
  const HandModel m = model(GetParam());
  std::array<Quat, kMaxSensors> q_WS{};
  ideal_sensor_orientations(m, bent(m), Quat::Identity(), q_WS.data());
  std::array<Vec3, kMaxSensors> B_S;
  B_S.fill(Vec3::Zero());
  const uint32_t disturbed = 1u << (m.layout.count - 1);  // the last finger sensor: a small pull (5 µT)
  fields(m, q_WS.data(), disturbed, Vec3(0.0, 0.0, 5.0), B_S.data());
  MagFreeState st;
  MagFreeParams p;
  std::array<double, kMaxSensors> step{};
  const double dt = 1e-2;
  for (double t = 0; t < 0.5 * p.clean_min_s; t += dt)
    mag_free_step(m, p, q_WS.data(), B_S.data(), true, dt, st, step.data());
  EXPECT_EQ(st.mag_used_mask, 1u) << "not yet: clean for less than clean_min_s";
  for (double t = 0; t < p.clean_min_s; t += dt)
    mag_free_step(m, p, q_WS.data(), B_S.data(), true, dt, st, step.data());
  const uint32_t all = (1u << m.layout.count) - 1u;
  EXPECT_EQ(st.mag_used_mask, all & ~disturbed);
}

TEST_P(MagFree, StepAllocatesNothing) {
  const HandModel m = model(GetParam());
  std::array<Quat, kMaxSensors> q_WS{};
  ideal_sensor_orientations(m, bent(m), Quat::Identity(), q_WS.data());
  std::array<Vec3, kMaxSensors> B_S;
  B_S.fill(Vec3::Zero());
  fields(m, q_WS.data(), 0, Vec3::Zero(), B_S.data());
  MagFreeState st;
  std::array<double, kMaxSensors> step{};
  const test::AllocCounter counter;
  for (int k = 0; k < 100; ++k) mag_free_step(m, MagFreeParams{}, q_WS.data(), B_S.data(), true, 1e-3, st, step.data());
  EXPECT_EQ(counter.allocations(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Layouts, MagFree,
                         ::testing::Values(LayoutId::kPaper12, LayoutId::kDevices11, LayoutId::kPrototype5),
                         [](const auto& layout) {
                           std::string n(layout_name(layout.param));
                           std::erase(n, '-');
                           return n;
                         });

TEST(MagFreeFilter, TheNameHandParsesToTheGatedRobustFilter) {
  const fusion::FilterModel f = fusion::make_filter_model("hand", {{"tau_mag_s", 5.0}}, 1e-3);
  EXPECT_EQ(f.name(), "hand");
  EXPECT_TRUE(std::holds_alternative<fusion::HandFilter::Coeffs>(f.coeffs));
  EXPECT_NE(fusion::find_filter("hand"), nullptr);
}

}  // namespace
}  // namespace hapticd::hand

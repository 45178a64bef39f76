// The finger field check of `filter: hand` (engine/hand/mag_free.h): a clean field counts after
// clean_min_s, a disturbed one does not; the step allocates nothing. The name `hand` is a filter of the
// registry. (The joints themselves: joint_filter_test.cpp.)
#include "engine/hand/mag_free.h"

#include <gtest/gtest.h>

#include "engine/fusion/registry.h"
#include "engine/hand/joints.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::hand {
namespace {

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
  const double dt = 1e-2;
  for (double t = 0; t < 0.5 * p.clean_min_s; t += dt) mag_free_step(m, p, q_WS.data(), B_S.data(), true, dt, st);
  EXPECT_EQ(st.mag_used_mask, 1u) << "not yet: clean for less than clean_min_s";
  for (double t = 0; t < p.clean_min_s; t += dt) mag_free_step(m, p, q_WS.data(), B_S.data(), true, dt, st);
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
  const test::AllocCounter counter;
  for (int k = 0; k < 100; ++k) mag_free_step(m, MagFreeParams{}, q_WS.data(), B_S.data(), true, 1e-3, st);
  EXPECT_EQ(counter.allocations(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Layouts, MagFree,
                         ::testing::Values(LayoutId::kPaper12, LayoutId::kDevices11, LayoutId::kPrototype5),
                         [](const auto& layout) {
                           std::string n(layout_name(layout.param));
                           std::erase(n, '-');
                           return n;
                         });

TEST(MagFreeFilter, TheNameHandParsesToItsOwnFilterType) {
  const fusion::FilterModel f = fusion::make_filter_model("hand", {{"tau_mag_s", 5.0}}, 1e-3);
  EXPECT_EQ(f.name(), "hand");
  EXPECT_TRUE(std::holds_alternative<fusion::HandFilter::Coeffs>(f.coeffs));
  EXPECT_NE(fusion::find_filter("hand"), nullptr);
}

}  // namespace
}  // namespace hapticd::hand

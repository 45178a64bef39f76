#include "engine/hand/hand_model.h"

#include <gtest/gtest.h>

#include "engine/core/error.h"

namespace hapticd::hand {
namespace {

TEST(HandModel, DefaultLengthsScaleWithHandLength) {
  const auto L = default_lengths_m(0.190);
  EXPECT_NEAR(L[1][0], 0.0504, 1e-4);  // index proximal 50.4 mm (notes §1)
  EXPECT_NEAR(L[0][2], 0.0300, 1e-4);  // thumb distal 30.0 mm
  const auto L2 = default_lengths_m(0.095);
  EXPECT_NEAR(L2[3][1], 0.5 * L[3][1], 1e-12);
}

TEST(HandModel, ExplicitLengthsOverrideDefaults) {
  HandParams p;
  p.length_override_m[1] = {0.045, 0.025, 0.0};
  const HandModel m = make_hand_model(p);
  EXPECT_DOUBLE_EQ(m.digits[1].length_m[0], 0.045);
  EXPECT_DOUBLE_EQ(m.digits[1].length_m[1], 0.025);
  EXPECT_NEAR(m.digits[1].length_m[2], 0.0184, 1e-4);
  p.length_override_m[2][0] = -1.0;
  EXPECT_THROW(make_hand_model(p), InputError);
}

TEST(HandModel, JointNamesRoundTrip) {
  EXPECT_EQ(joint_name(joint_index(Finger::kIndex, Dof::kBaseFlexion)), "index_proximal_flexion");
  EXPECT_EQ(joint_name(joint_index(Finger::kThumb, Dof::kDistalFlexion)), "thumb_distal_flexion");
  EXPECT_EQ(joint_anatomical_name(joint_index(Finger::kLittle, Dof::kMiddleFlexion)), "little_pip_flexion");
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_EQ(joint_from_name(joint_name(j)), j);
    EXPECT_EQ(joint_from_name(joint_anatomical_name(j)), j);
  }
  EXPECT_EQ(joint_from_name("nope"), -1);
  for (int s = 0; s < kNumSegments; ++s) EXPECT_EQ(segment_from_name(segment_name(s)), s);
}

TEST(HandModel, TableILimits) {
  const HandModel m = make_hand_model({});
  const auto& pip = m.limits[static_cast<size_t>(joint_index(Finger::kLittle, Dof::kMiddleFlexion))];
  EXPECT_NEAR(rad_to_deg(pip.hi), 135.0, 1e-9);
  const auto& mcp = m.limits[static_cast<size_t>(joint_index(Finger::kIndex, Dof::kBaseFlexion))];
  EXPECT_NEAR(rad_to_deg(mcp.lo), -40.0, 1e-9);
  const auto& abd = m.limits[static_cast<size_t>(joint_index(Finger::kMiddle, Dof::kBaseAbduction))];
  EXPECT_NEAR(rad_to_deg(abd.hi - abd.lo), 45.0, 1e-9);
  const auto& ip = m.limits[static_cast<size_t>(joint_index(Finger::kThumb, Dof::kDistalFlexion))];
  EXPECT_NEAR(rad_to_deg(ip.lo), -10.0, 1e-9);

  JointAngles q;
  q(Finger::kIndex, Dof::kMiddleFlexion) = deg_to_rad(150);
  q(Finger::kRing, Dof::kBaseFlexion) = deg_to_rad(-60);
  q(Finger::kThumb, Dof::kBaseFlexion) = deg_to_rad(45);
  uint32_t mask = 0;
  apply_limits(m, q, &mask);
  EXPECT_NEAR(rad_to_deg(q(Finger::kIndex, Dof::kMiddleFlexion)), 110.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(q(Finger::kRing, Dof::kBaseFlexion)), -40.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(q(Finger::kThumb, Dof::kBaseFlexion)), 45.0, 1e-9);
  EXPECT_EQ(mask, (1u << joint_index(Finger::kIndex, Dof::kMiddleFlexion)) |
                      (1u << joint_index(Finger::kRing, Dof::kBaseFlexion)));
}

TEST(HandModel, CouplingsFollowTheLayout) {
  HandParams p;
  p.layout = LayoutId::kPaper12;
  const HandModel m12 = make_hand_model(p);
  EXPECT_FALSE(m12.thumb_ip_coupled);
  JointAngles q;
  q(Finger::kIndex, Dof::kMiddleFlexion) = 1.0;
  q(Finger::kThumb, Dof::kMiddleFlexion) = 1.0;
  q(Finger::kThumb, Dof::kDistalFlexion) = 0.3;
  JointAngles a = q;
  apply_couplings(m12, a);
  EXPECT_DOUBLE_EQ(a(Finger::kIndex, Dof::kDistalFlexion), 0.88);
  EXPECT_DOUBLE_EQ(a(Finger::kThumb, Dof::kDistalFlexion), 0.3);  // sensed, not coupled
  p.layout = LayoutId::kDevices11;
  const HandModel m11 = make_hand_model(p);
  EXPECT_TRUE(m11.thumb_ip_coupled);
  a = q;
  apply_couplings(m11, a);
  EXPECT_DOUBLE_EQ(a(Finger::kThumb, Dof::kDistalFlexion), 0.77);
}

TEST(HandModel, Layouts) {
  struct Case {
    LayoutId id;
    const char* name;
    int count;
  };
  for (const Case c : {Case{LayoutId::kPaper12, "paper-12", 12}, Case{LayoutId::kDevices11, "devices-11", 11},
                       Case{LayoutId::kPrototype6, "prototype-6", 6}, Case{LayoutId::kPrototype5, "prototype-5", 5}}) {
    HandParams p;
    p.layout = c.id;
    const HandModel m = make_hand_model(p);
    EXPECT_EQ(m.layout.count, c.count) << c.name;
    EXPECT_EQ(layout_name(c.id), c.name);
    EXPECT_EQ(layout_from_name(c.name), c.id);
    EXPECT_EQ(m.layout.sensors[0].segment, kPalmSegment);
    for (int i = 0; i < m.layout.count; ++i) {
      const auto& s = m.layout.sensors[static_cast<size_t>(i)];
      EXPECT_EQ(m.layout.sensor_of_segment[static_cast<size_t>(s.segment)], i);
      EXPECT_GT(s.X_GS.translation().z(), 0.0);  // on the back of the hand
    }
  }
  EXPECT_THROW(layout_from_name("paper-13"), InputError);
  HandParams p;
  p.layout = LayoutId::kDevices11;
  const HandModel m = make_hand_model(p);
  const int thumb_mid = m.layout.sensor_of_segment[static_cast<size_t>(segment_index(Finger::kThumb, 1))];
  ASSERT_GE(thumb_mid, 0);
  EXPECT_TRUE(m.layout.sensors[static_cast<size_t>(thumb_mid)].on_device);
  EXPECT_EQ(m.layout.sensor_of_segment[static_cast<size_t>(segment_index(Finger::kThumb, 2))], -1);
  p.layout = LayoutId::kPrototype5;
  const HandModel m5 = make_hand_model(p);
  EXPECT_FALSE(m5.joint_sensed[static_cast<size_t>(joint_index(Finger::kMiddle, Dof::kBaseFlexion))]);
  EXPECT_TRUE(m5.joint_sensed[static_cast<size_t>(joint_index(Finger::kIndex, Dof::kMiddleFlexion))]);
  EXPECT_FALSE(m5.joint_sensed[static_cast<size_t>(joint_index(Finger::kIndex, Dof::kDistalFlexion))]);
}

}  // namespace
}  // namespace hapticd::hand

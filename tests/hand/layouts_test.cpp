// engine/hand/layouts.h (the declaration the scene, fusion and calibration read) against the layouts
// make_layout() builds, and hand::compile (the scene's hand section → HandModel).
#include <gtest/gtest.h>

#include "engine/hand/compile.h"
#include "engine/hand/hand_model.h"

namespace hapticd::hand {
namespace {

TEST(Layouts, DeclarationsMatchTheBuiltLayouts) {
  for (const LayoutDecl& d : kLayouts) {
    HandParams p;
    p.layout = d.id;
    const HandModel m = make_hand_model(p);
    EXPECT_EQ(m.layout.count, d.sensor_count) << d.name;
    bool on_device = false;
    for (int i = 0; i < m.layout.count; ++i) on_device |= m.layout.sensors[static_cast<size_t>(i)].on_device;
    EXPECT_EQ(on_device, d.fingertip_devices) << d.name;
    EXPECT_EQ(layout_name(d.id), d.name);
    EXPECT_EQ(layout_from_name(d.name), d.id);
  }
  EXPECT_THROW(layout_from_name("paper-13"), InputError);
}

TEST(HandCompile, SceneSectionToModel) {
  scene::HandSpec h;
  h.side = HandSide::kLeft;
  h.sensor_layout = LayoutId::kDevices11;
  h.link_lengths_m[1] = {0.07, 0.045, 0.026, 0.019};  // index: metacarpal (fixed in the palm) then three
  h.X_WA.p_m = Vec3(0.1, 0.2, 0.8);
  const Compiled c = compile(h);
  EXPECT_EQ(c.model.side, HandSide::kLeft);
  EXPECT_EQ(c.model.layout.id, LayoutId::kDevices11);
  EXPECT_DOUBLE_EQ(c.model.digits[1].length_m[0], 0.045);
  EXPECT_DOUBLE_EQ(c.model.digits[1].length_m[2], 0.019);
  EXPECT_FALSE(c.calibration);
  EXPECT_EQ(c.p_W_wrist_anchor, Vec3(0.1, 0.2, 0.8));
  EXPECT_DOUBLE_EQ(c.joint_heading_tau_s, 1.0);  // default on for layouts with devices
  h.joint_heading_tau_s = 0.0;
  EXPECT_DOUBLE_EQ(compile(h).joint_heading_tau_s, 0.0);
  h.sensor_layout = LayoutId::kPaper12;
  h.joint_heading_tau_s.reset();
  EXPECT_DOUBLE_EQ(compile(h).joint_heading_tau_s, 0.0);
}

}  // namespace
}  // namespace hapticd::hand

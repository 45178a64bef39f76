// The sense half's remove_device_field stage: `hand.device_compensation: true` compiles the devices'
// magnets into the Model, and the stage takes exactly their predicted field (engine/hand/device_field.h,
// at the previous tick's hand pose) off every fresh magnetometer sample of the tick; off, it does nothing.
#include <gtest/gtest.h>

#include <string>

#include "engine/hand/device_field.h"
#include "engine/hand/kinematics.h"
#include "engine/loop/data.h"
#include "engine/loop/model.h"
#include "engine/loop/stages.h"
#include "engine/scene/scene.h"

namespace hapticd::loop {
namespace {

Model compile_text(const std::string& yaml) { return compile(scene::parse_scene(yaml, "scene.yaml", ".", {false})); }

std::string scene_with(bool compensate) {
  return std::string("format: hapticd-scene/1\nhand: {sensor_layout: devices-11, device_compensation: ") +
         (compensate ? "true" : "false") +
         "}\ndevices:\n  - {finger: thumb, driver: sim}\n  - {finger: index, driver: sim}\n";
}

// one tick's frames with a fresh magnetometer sample on every sensor, and a known previous hand pose
void prepare(const Model& m, Data& d) {
  d.fusion.frame_count = 2;
  for (int f = 0; f < 2; ++f) {
    for (int s = 0; s < m.hand.layout.count; ++s) {
      fusion::SensorInput& in = d.fusion.inputs[static_cast<size_t>(f)][static_cast<size_t>(s)];
      in.present = in.mag_fresh = true;
      in.mag_uT = Vec3(10.0 * f, 20.0, -40.0 + s);
    }
  }
  hand::JointAngles q{};
  q(Finger::kIndex, hand::Dof::kBaseFlexion) = 0.8;
  q(Finger::kThumb, hand::Dof::kBaseFlexion) = 0.4;
  hand::forward_kinematics(m.hand, q, Pose::Identity(), d.hand.pose);
  d.hand_pose_known = true;
}

TEST(RemoveDeviceField, TakesThePredictedFieldOffEveryFreshSample) {
  const Model m = compile_text(scene_with(true));
  ASSERT_EQ(m.device_field.magnet_count, 2) << "one magnet per scene device";
  Data d = make_data(m);
  prepare(m, d);
  const auto before = d.fusion.inputs;
  std::array<Vec3, kMaxSensors> dB{};
  hand::device_field_change_S_uT(m.hand, m.device_field, d.hand.pose, nullptr, dB.data());
  double largest = 0.0;
  for (int s = 0; s < m.hand.layout.count; ++s) largest = std::max(largest, dB[static_cast<size_t>(s)].norm());
  ASSERT_GT(largest, 1.0) << "the flexed fingers move their magnets: a field change of µT";
  stage_remove_device_field(m, d);
  for (int f = 0; f < 2; ++f) {
    for (int s = 0; s < m.hand.layout.count; ++s) {
      const Vec3 removed = before[static_cast<size_t>(f)][static_cast<size_t>(s)].mag_uT -
                           d.fusion.inputs[static_cast<size_t>(f)][static_cast<size_t>(s)].mag_uT;
      EXPECT_LT((removed - dB[static_cast<size_t>(s)]).norm(), 1e-12) << "frame " << f << " sensor " << s;
    }
  }
  // the latest sample per sensor follows the last frame
  EXPECT_EQ(d.fusion.sensors[3].mag_uT, d.fusion.inputs[1][3].mag_uT);
}

TEST(RemoveDeviceField, IsOffByDefaultAndBeforeAnyPose) {
  const Model off = compile_text(scene_with(false));
  EXPECT_EQ(off.device_field.magnet_count, 0);
  Data d = make_data(off);
  prepare(off, d);
  const auto before = d.fusion.inputs;
  stage_remove_device_field(off, d);
  EXPECT_EQ(d.fusion.inputs[1][3].mag_uT, before[1][3].mag_uT);

  const Model on = compile_text(scene_with(true));
  Data d2 = make_data(on);
  prepare(on, d2);
  d2.hand_pose_known = false;  // no tick has tracked the hand yet
  stage_remove_device_field(on, d2);
  EXPECT_EQ(d2.fusion.inputs[1][3].mag_uT, before[1][3].mag_uT);
}

}  // namespace
}  // namespace hapticd::loop

// The devices' field prediction: nothing to remove at the zero pose (where the magnetometers were
// calibrated in place) or on the magnet's own segment; the field of the other segments' magnets moves
// with the pose and scales with the moment. (Agreement with the simulated glove's physics:
// tests/drivers/glove/sim/sim_glove_test.cpp, EnginePredictsTheDevicesFieldAtEverySensor.)
#include "engine/hand/device_field.h"

#include <gtest/gtest.h>

#include "engine/hand/joints.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::hand {
namespace {

HandModel devices_hand() {
  HandParams p;
  p.layout = LayoutId::kDevices11;
  return make_hand_model(p);
}

std::array<bool, kNumFingers> all_fingers() {
  std::array<bool, kNumFingers> on{};
  on.fill(true);
  return on;
}

JointAngles grasp(const HandModel& m) {
  JointAngles q{};
  for (int f = 1; f < kNumFingers; ++f) {
    const auto F = static_cast<Finger>(f);
    q(F, Dof::kBaseFlexion) = 0.6 + 0.1 * f;
    q(F, Dof::kBaseAbduction) = 0.05 * (f - 2);
    q(F, Dof::kMiddleFlexion) = 0.9;
  }
  q(Finger::kThumb, Dof::kBaseFlexion) = 0.4;
  q(Finger::kThumb, Dof::kMiddleFlexion) = 0.5;
  apply_couplings(m, q);
  return q;
}

TEST(DeviceField, OneMagnetPerDeviceOnTheDevicesSegment) {
  const HandModel m = devices_hand();
  const DeviceFieldModel field = make_device_field_model(m, all_fingers());
  EXPECT_EQ(field.magnet_count, kNumFingers);
  for (int f = 0; f < kNumFingers; ++f) {
    const DeviceMagnet& mag = field.magnets[static_cast<size_t>(f)];
    const int sensor = m.layout.sensor_of_segment[static_cast<size_t>(mag.segment)];
    ASSERT_GE(sensor, 0) << "finger " << f;
    EXPECT_TRUE(m.layout.sensors[static_cast<size_t>(sensor)].on_device);
  }
  std::array<bool, kNumFingers> none{};
  EXPECT_EQ(make_device_field_model(m, none).magnet_count, 0);
}

TEST(DeviceField, NothingToRemoveAtTheZeroPose) {
  const HandModel m = devices_hand();
  const DeviceFieldModel field = make_device_field_model(m, all_fingers());
  HandPose pose;
  forward_kinematics(m, JointAngles{}, pose);
  std::array<Vec3, kMaxSensors> dB{};
  device_field_change_S_uT(m, field, pose, nullptr, dB.data());
  double largest_ref = 0.0;
  for (int i = 0; i < m.layout.count; ++i) {
    EXPECT_LT(dB[static_cast<size_t>(i)].norm(), 1e-12);
    largest_ref = std::max(largest_ref, field.B_ref_S_uT[static_cast<size_t>(i)].norm());
  }
  EXPECT_GT(largest_ref, 20.0);  // the reference itself is large: the devices sit close
}

TEST(DeviceField, OwnSegmentConstantOthersMoveAndScaleWithTheMoment) {
  const HandModel m = devices_hand();
  std::array<bool, kNumFingers> index_only{};
  index_only[static_cast<size_t>(Finger::kIndex)] = true;
  const DeviceFieldModel field = make_device_field_model(m, index_only);
  HandPose pose;
  forward_kinematics(m, grasp(m), pose);
  std::array<Vec3, kMaxSensors> dB{}, dB2{};
  test::AllocCounter allocs;
  device_field_change_S_uT(m, field, pose, nullptr, dB.data());
  std::array<double, kNumFingers> twice{};
  twice.fill(2.0);
  device_field_S_uT(m, field, pose, twice.data(), dB2.data());
  EXPECT_EQ(allocs.allocations(), 0u);
  const int own = m.layout.sensor_of_segment[static_cast<size_t>(segment_index(Finger::kIndex, 1))];
  const int prox = m.layout.sensor_of_segment[static_cast<size_t>(segment_index(Finger::kIndex, 0))];
  const int middle = m.layout.sensor_of_segment[static_cast<size_t>(segment_index(Finger::kMiddle, 1))];
  EXPECT_LT(dB[static_cast<size_t>(own)].norm(), 1e-9);    // carried with the sensor: in its offset
  EXPECT_GT(dB[static_cast<size_t>(prox)].norm(), 0.01);   // the PIP flexed: the magnet moved (5 cm away: little)
  EXPECT_GT(dB[static_cast<size_t>(middle)].norm(), 5.0);  // the neighbour device, 2 cm away, changed a lot
  for (int i = 0; i < m.layout.count; ++i) {
    Vec3 B1[kMaxSensors];
    device_field_S_uT(m, field, pose, nullptr, B1);
    EXPECT_NEAR((dB2[static_cast<size_t>(i)] - 2.0 * B1[i]).norm(), 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace hapticd::hand

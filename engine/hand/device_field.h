// The fingertip devices' own magnetic field at the glove's magnetometers, predicted from the hand's
// pose so that it can be removed before fusion. This is the paper's known weakness (its devices' servo
// motors bent the magnetometers' reading by about 10° of joint error): a servo motor is a small
// permanent-magnet dipole carried by a finger segment, so where it is relative to each sensor — and
// therefore the field it adds — follows from forward kinematics, in the palm frame, without any heading.
//
// What is removed is the change since the zero pose: the magnetometers are calibrated in place with the
// devices mounted and the hand flat (paper §II), so their hard-iron offsets already hold the devices'
// field at that posture. A sensor on the same segment as a magnet sees a constant field: already in its
// offset, so it gets no correction. Frames: G = carrying segment, P = palm, S = sensor. Units: m, A·m², µT.
#pragma once

#include <array>

#include "engine/core/finger.h"
#include "engine/hand/kinematics.h"

namespace hapticd::hand {

// The magnet of one device (its servo motor), as the device's data sheet or a measurement gives it.
struct DeviceMagnetSpec {
  Vec3 offset_from_sensor_m = Vec3(0.020, 0.0, 0.0);  // from the device's own sensor, segment frame G
  Vec3 offset_from_distal_m = Vec3(0.0, 0.0, 0.012);  // from the distal segment's middle, when no sensor rides on it
  Vec3 moment_G_Am2 = Vec3(0.0, 0.0, 0.005);          // magnetic moment in G (notes/haptics: 0.005–0.03 A·m²)
};

struct DeviceMagnet {
  int segment = -1;  // carrying segment; -1: no device on this finger
  Vec3 p_G_m = Vec3::Zero();
  Vec3 m_G_Am2 = Vec3::Zero();
};

struct DeviceFieldModel {
  int magnet_count = 0;                             // devices on the hand (0: nothing to remove)
  std::array<DeviceMagnet, kNumFingers> magnets{};  // by finger
  std::array<Vec3, kMaxSensors> B_ref_S_uT{};       // their field at each sensor at the zero pose
};

// Magnets for the fingers in `on` (a device sits on the segment of the finger's on-device sensor when
// the layout has one, else on the distal phalanx), with the reference field computed from `model`.
DeviceFieldModel make_device_field_model(const HandModel& model, const std::array<bool, kNumFingers>& on,
                                         const DeviceMagnetSpec& spec = {});
// Recomputes the zero-pose reference after the model changed (zero-pose mounts, fitted link lengths).
void update_device_field_reference(const HandModel& model, DeviceFieldModel& field);

// Field of every magnet at sensor i in its own frame, summed, for sensors [0, layout.count), at `pose`
// (palm-frame part of forward kinematics). moment_scale[f] multiplies finger f's moment (motor current;
// nullptr: 1). Allocates nothing.
void device_field_S_uT(const HandModel& model, const DeviceFieldModel& field, const HandPose& pose,
                       const double* moment_scale, Vec3* B_S_uT);
// What to subtract from each calibrated magnetometer reading: the field now minus at the zero pose.
void device_field_change_S_uT(const HandModel& model, const DeviceFieldModel& field, const HandPose& pose,
                              const double* moment_scale, Vec3* dB_S_uT);

}  // namespace hapticd::hand

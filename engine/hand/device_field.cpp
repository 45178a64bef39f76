#include "engine/hand/device_field.h"

#include "engine/core/magnetic_dipole.h"

namespace hapticd::hand {

DeviceFieldModel make_device_field_model(const HandModel& model, const std::array<bool, kNumFingers>& on,
                                         const DeviceMagnetSpec& spec) {
  DeviceFieldModel field;
  for (int f = 0; f < kNumFingers; ++f) {
    if (!on[static_cast<size_t>(f)]) continue;
    DeviceMagnet& mag = field.magnets[static_cast<size_t>(f)];
    const int carrier = device_sensor(model.layout, static_cast<Finger>(f));
    if (carrier >= 0) {
      const SensorSpec& s = model.layout.sensors[static_cast<size_t>(carrier)];
      mag.segment = s.segment;
      mag.p_G_m = s.X_GS.translation() + spec.offset_from_sensor_m;
    } else {
      mag.segment = segment_index(static_cast<Finger>(f), 2);
      mag.p_G_m = Vec3(0.5 * model.digits[static_cast<size_t>(f)].length_m[2], 0.0, 0.0) + spec.offset_from_distal_m;
    }
    mag.m_G_Am2 = spec.moment_G_Am2;
    ++field.magnet_count;
  }
  update_device_field_reference(model, field);
  return field;
}

void update_device_field_reference(const HandModel& model, DeviceFieldModel& field) {
  HandPose zero;
  forward_kinematics(model, JointAngles{}, zero);
  field.B_ref_S_uT.fill(Vec3::Zero());
  device_field_S_uT(model, field, zero, nullptr, field.B_ref_S_uT.data());
}

void device_field_S_uT(const HandModel& model, const DeviceFieldModel& field, const HandPose& pose,
                       const double* moment_scale, Vec3* B_S_uT) {
  const int n = model.layout.count;
  for (int i = 0; i < n; ++i) B_S_uT[i] = Vec3::Zero();
  if (field.magnet_count == 0) return;
  for (size_t f = 0; f < kNumFingers; ++f) {
    const DeviceMagnet& mag = field.magnets[f];
    if (mag.segment < 0) continue;
    const Pose& X_PG = pose.X_PG[static_cast<size_t>(mag.segment)];
    const Vec3 p_P_mag = X_PG * mag.p_G_m;
    const Vec3 m_P = X_PG.linear() * mag.m_G_Am2 * (moment_scale ? moment_scale[f] : 1.0);
    for (int i = 0; i < n; ++i) {
      const SensorSpec& s = model.layout.sensors[static_cast<size_t>(i)];
      const Pose& X_PGs = pose.X_PG[static_cast<size_t>(s.segment)];
      const Vec3 p_P_sensor = X_PGs * s.X_GS.translation();
      const Vec3 B_P = dipole_field_uT(m_P, p_P_mag, p_P_sensor);
      B_S_uT[i] += s.X_GS.linear().transpose() * (X_PGs.linear().transpose() * B_P);
    }
  }
}

void device_field_change_S_uT(const HandModel& model, const DeviceFieldModel& field, const HandPose& pose,
                              const double* moment_scale, Vec3* dB_S_uT) {
  device_field_S_uT(model, field, pose, moment_scale, dB_S_uT);
  if (field.magnet_count == 0) return;
  for (int i = 0; i < model.layout.count; ++i) dB_S_uT[i] -= field.B_ref_S_uT[static_cast<size_t>(i)];
}

}  // namespace hapticd::hand

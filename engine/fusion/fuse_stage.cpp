#include "engine/fusion/fuse_stage.h"

#include <algorithm>

namespace hapticd::fusion {

void make_fusion_data(const FusionModel& model, FusionData& data) {
  for (int i = 0; i < model.sensor_count && i < kMaxSensors; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    data.sensors[ii].filter = make_filter_data(model.sensors[ii].filter);
  }
}

void calibrate_step(const FusionModel& model, FusionData& data, const GloveFrame& frame) noexcept {
  for (auto& d : data.sensors) d.present = d.imu_fresh = d.mag_fresh = false;
  for (int i = 0; i < frame.sensor_count && i < kMaxSensors; ++i) {
    const RawSensorSample& raw = frame.sensors[static_cast<std::size_t>(i)];
    if (raw.sensor_id >= model.sensor_count) continue;
    SensorFusionData& d = data.sensors[raw.sensor_id];
    d.present = (raw.status & kSensorPresent) && !(raw.status & kSensorI2cError);
    if (!d.present) continue;
    const CalibratedSample c = apply_calibration(model.sensors[raw.sensor_id].calibration, model.ranges, raw);
    d.imu_fresh = raw.status & kImuFresh;
    d.mag_fresh = (raw.status & kMagFresh) && !(raw.status & kMagOverflow);
    if (d.imu_fresh) {
      d.gyr_rad_s = c.gyr_rad_s;
      d.acc_m_s2 = c.acc_m_s2;
    }
    if (d.mag_fresh) d.mag_uT = c.mag_uT;
  }
}

void fuse_step(const FusionModel& model, FusionData& data, double dt_s) noexcept {
  for (int i = 0; i < model.sensor_count && i < kMaxSensors; ++i) {
    const FilterModel& fm = model.sensors[static_cast<std::size_t>(i)].filter;
    SensorFusionData& d = data.sensors[static_cast<std::size_t>(i)];
    if (!fm.valid()) continue;
    d.pending_dt_s += dt_s;
    if (!d.present) continue;
    // A stale IMU sample still moves the filter on by dt with the last rate (the sensor answered late);
    // after frames without the sensor, the whole gap is integrated at once (clamped by the filter).
    update_filter(fm, d.filter, d.gyr_rad_s, d.acc_m_s2, d.mag_fresh ? &d.mag_uT : nullptr, d.pending_dt_s);
    d.last_update_dt_s = d.pending_dt_s;
    d.pending_dt_s = 0.0;
    d.q_WS = d.filter.guard.q_WS;
    d.status = filter_status(fm, d.filter);
  }
}

void calibrate_frames(const FusionModel& model, FusionData& data, const GloveFrame* frames, int count) noexcept {
  data.frame_count = 0;
  for (int f = 0; f < count && f < kMaxFramesPerTick; ++f) {
    const GloveFrame& frame = frames[f];
    const auto fi = static_cast<std::size_t>(f);
    double dt = model.nominal_dt_s;
    if (data.have_glove_time && frame.glove_time_us > data.last_glove_time_us) {
      const double g = 1e-6 * static_cast<double>(frame.glove_time_us - data.last_glove_time_us);
      if (g <= 0.5) dt = g;
    }
    data.last_glove_time_us = frame.glove_time_us;
    data.have_glove_time = true;
    data.frame_dt_s[fi] = dt;
    for (auto& in : data.inputs[fi]) in = SensorInput{};
    for (int i = 0; i < frame.sensor_count && i < kMaxSensors; ++i) {
      const RawSensorSample& raw = frame.sensors[static_cast<std::size_t>(i)];
      if (raw.sensor_id >= model.sensor_count) continue;
      SensorInput& in = data.inputs[fi][raw.sensor_id];
      in.present = (raw.status & kSensorPresent) && !(raw.status & kSensorI2cError);
      if (!in.present) continue;
      const CalibratedSample c = apply_calibration(model.sensors[raw.sensor_id].calibration, model.ranges, raw);
      in.imu_fresh = raw.status & kImuFresh;
      in.mag_fresh = (raw.status & kMagFresh) && !(raw.status & kMagOverflow);
      in.gyr_rad_s = c.gyr_rad_s;
      in.acc_m_s2 = c.acc_m_s2;
      in.mag_uT = c.mag_uT;
      SensorFusionData& d = data.sensors[raw.sensor_id];
      if (in.imu_fresh) {
        d.gyr_rad_s = c.gyr_rad_s;
        d.acc_m_s2 = c.acc_m_s2;
      }
      if (in.mag_fresh) d.mag_uT = c.mag_uT;
    }
    data.frame_count = f + 1;
  }
}

void fuse_frames(const FusionModel& model, FusionData& data) noexcept {
  for (int f = 0; f < data.frame_count; ++f) {
    const auto fi = static_cast<std::size_t>(f);
    for (int i = 0; i < model.sensor_count && i < kMaxSensors; ++i) {
      const auto si = static_cast<std::size_t>(i);
      SensorFusionData& d = data.sensors[si];
      const SensorInput& in = data.inputs[fi][si];
      d.present = in.present;
      d.imu_fresh = in.imu_fresh;
      d.mag_fresh = in.mag_fresh;
      const FilterModel& fm = model.sensors[si].filter;
      if (!fm.valid()) continue;
      d.pending_dt_s += data.frame_dt_s[fi];
      if (!in.present) continue;
      // a stale IMU sample (sensor answered late) moves the filter on with the last rate
      const Vec3& g = in.imu_fresh ? in.gyr_rad_s : d.gyr_rad_s;
      const Vec3& a = in.imu_fresh ? in.acc_m_s2 : d.acc_m_s2;
      update_filter(fm, d.filter, g, a, in.mag_fresh ? &in.mag_uT : nullptr, d.pending_dt_s);
      d.last_update_dt_s = d.pending_dt_s;
      d.pending_dt_s = 0.0;
      d.q_WS = d.filter.guard.q_WS;
      d.status = filter_status(fm, d.filter);
    }
  }
}

Quat orientation_at_sample_time(const FusionModel& model, const SensorFusionData& d) noexcept {
  const double h_s = model.imu_delay_s - 0.5 * d.last_update_dt_s;
  const Vec3 half_angle = 0.5 * h_s * d.gyr_rad_s;  // rotation vector / 2, in the sensor frame
  const double t2 = half_angle.squaredNorm();
  if (!(t2 < 0.25)) return d.q_WS;  // a rate beyond the ranges (or not finite): no turn
  // exp of the half-angle vector to second order, renormalised
  const Vec3 v = half_angle * (1.0 - t2 / 6.0);
  const Quat dq(1.0 - 0.5 * t2, v.x(), v.y(), v.z());
  return (d.q_WS * dq).normalized();
}

FusionModel make_fusion_model(int sensor_count, const std::string& filter, const ParamMap& params,
                              double nominal_dt_s) {
  FusionModel m;
  m.sensor_count = std::clamp(sensor_count, 0, kMaxSensors);
  m.nominal_dt_s = nominal_dt_s;
  const FilterModel f = make_filter_model(filter, params, nominal_dt_s);  // compiled once, copied per sensor
  for (auto& s : m.sensors) s.filter = f;
  return m;
}

void rotate_heading(const FusionModel& model, FusionData& data, int sensor, double angle_rad) noexcept {
  if (sensor < 0 || sensor >= model.sensor_count || sensor >= kMaxSensors) return;
  const auto si = static_cast<std::size_t>(sensor);
  SensorFusionData& d = data.sensors[si];
  if (!model.sensors[si].filter.valid()) return;
  rotate_filter_heading(d.filter, angle_rad);
  d.q_WS = d.filter.guard.q_WS;
}

}  // namespace hapticd::fusion

// The per-sensor fusion stages of the loop: calibrate (counts → SI, corrections) and fuse (one orientation
// filter per sensor). Stage functions take (const FusionModel&, FusionData&) and allocate nothing, lock
// nothing and throw nothing. Each sensor's filter is compiled into the Model (FilterModel: parameters and
// coefficients) and its state is a value in Data (FilterData, registry.h): no heap object per sensor.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "engine/core/glove_frame.h"
#include "engine/fusion/calibration.h"
#include "engine/fusion/registry.h"

namespace hapticd::fusion {

struct SensorFusionModel {
  SensorCalibration calibration;
  FilterModel filter;  // compiled by make_filter_model (registry.h); none = not fused
};

struct FusionModel {
  int sensor_count = 0;
  SensorRanges ranges;          // count scales of the glove's chips
  double nominal_dt_s = 0.001;  // loop period
  std::array<SensorFusionModel, kMaxSensors> sensors;
};

struct SensorFusionData {
  // calibrate stage writes:
  Vec3 gyr_rad_s = Vec3::Zero(), acc_m_s2 = Vec3::Zero(), mag_uT = Vec3::Zero();
  bool present = false;    // the sensor answered in this frame
  bool imu_fresh = false;  // acc/gyro are a new sample
  bool mag_fresh = false;  // mag is a new sample (not overflowed)
  // fuse stage writes:
  Quat q_WS = Quat::Identity();
  FilterStatus status;
  FilterData filter;          // the filter's state (save: copy it; restore: assign it back)
  double pending_dt_s = 0.0;  // time since this sensor's last update (grows while it does not answer)
};

// Glove frames one tick can carry (the loop takes at most this many per tick).
inline constexpr int kMaxFramesPerTick = 8;

// One calibrated sample of one sensor from one glove frame (written by calibrate_frames).
struct SensorInput {
  Vec3 gyr_rad_s = Vec3::Zero(), acc_m_s2 = Vec3::Zero(), mag_uT = Vec3::Zero();
  bool present = false, imu_fresh = false, mag_fresh = false;
};

struct FusionData {
  // calibrate_frames writes: every frame of this tick, oldest first, and its real dt
  std::array<std::array<SensorInput, kMaxSensors>, kMaxFramesPerTick> inputs{};
  std::array<double, kMaxFramesPerTick> frame_dt_s{};
  int frame_count = 0;
  std::uint64_t last_glove_time_us = 0;  // time of the last frame seen
  bool have_glove_time = false;
  // fuse (per sensor): the latest calibrated values, q_WS and status
  std::array<SensorFusionData, kMaxSensors> sensors;
};

// Sets every sensor's filter state to its start (setup; allocates nothing, throws nothing).
void make_fusion_data(const FusionModel& model, FusionData& data);

void calibrate_step(const FusionModel& model, FusionData& data, const GloveFrame& frame) noexcept;

// The loop's stages: calibrate every glove frame of the tick (dt from the glove's own clock; the
// nominal period when it is missing, not increasing or longer than 0.5 s), then run every sensor's
// filter once per frame in order, so no gyroscope sample is skipped when frames bunch up.
void calibrate_frames(const FusionModel& model, FusionData& data, const GloveFrame* frames, int count) noexcept;
void fuse_frames(const FusionModel& model, FusionData& data) noexcept;

// A model with `sensor_count` sensors, all with the same filter and default calibration (setup helper;
// throws InputError on a bad filter name or parameter).
FusionModel make_fusion_model(int sensor_count, const std::string& filter, const ParamMap& params, double nominal_dt_s);
// dt_s: time since the previous frame (real dt). Sensors that did not answer keep their last q_WS.
void fuse_step(const FusionModel& model, FusionData& data, double dt_s) noexcept;

// Turns sensor `sensor`'s filter estimate about world z by angle_rad (a heading correction from outside the
// filter: the hand's joint constraints, engine/hand/heading_constraint.h) and updates
// data.sensors[sensor].q_WS. Ignored for a sensor without a filter, before initialisation or when not finite.
void rotate_heading(const FusionModel& model, FusionData& data, int sensor, double angle_rad) noexcept;

}  // namespace hapticd::fusion

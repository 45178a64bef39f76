// The per-sensor fusion stages of the loop: calibrate (counts → SI, corrections) and fuse (one orientation
// filter per sensor). Stage functions take (const FusionModel&, FusionData&) and allocate nothing, lock
// nothing and throw nothing. Each sensor's filter is compiled into the Model (FilterModel: parameters and
// coefficients) and its state is a value in Data (FilterData, registry.h): no heap object per sensor.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "engine/core/glove_frame.h"
#include "engine/core/sensor_units.h"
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
  // How late the IMU's samples are (its low-pass filter): the glove's `imu_delay_s` (engine/scene).
  double imu_delay_s = kMpu6050Dlpf3Delay_s;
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
  FilterData filter;              // the filter's state (save: copy it; restore: assign it back)
  double pending_dt_s = 0.0;      // time since this sensor's last update (grows while it does not answer)
  double last_update_dt_s = 0.0;  // the dt of the filter's last update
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

// Sensor d's orientation at its newest sample's time (what the hand is built from). A filter's q_WS is
// the orientation imu_delay_s − dt/2 before that: the IMU's samples come imu_delay_s late (its low-pass
// filter), and the filter's rectangle rule, which applies the newest rate over the whole interval before
// it, runs half an interval ahead. So q_WS is turned on by the sensor's rate over that time (a small
// rotation; second-order series, no trigonometry). At 100 frames/s and the firmware's 4.8 ms the two
// nearly cancel; at 1 kHz it is 4.3 ms ahead. Allocates nothing.
Quat orientation_at_sample_time(const FusionModel& model, const SensorFusionData& d) noexcept;

// Turns sensor `sensor`'s filter estimate about world z by angle_rad (a heading correction from outside the
// filter: the hand's joint constraints, engine/hand/heading_constraint.h) and updates
// data.sensors[sensor].q_WS. Ignored for a sensor without a filter, before initialisation or when not finite.
void rotate_heading(const FusionModel& model, FusionData& data, int sensor, double angle_rad) noexcept;

}  // namespace hapticd::fusion

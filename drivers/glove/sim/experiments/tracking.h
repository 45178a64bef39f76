// The tracking benchmark: the seed paper's three experiments through the simulated glove, the hand
// calibration (gyro bias, zero pose, pinch link lengths) and tracking (fusion filter + engine/hand).
// Used by `hapticd bench tracking` (cmd_bench_tracking.cpp) and its tests.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/sensor_units.h"
#include "engine/fusion/params.h"
#include "engine/hand/calibration.h"
#include "engine/hand/hand_model.h"
#include "engine/loop/model.h"

namespace hapticd::experiments {

// An experiment is a scene file, scenes/experiments/<name>.yaml: its simulated glove's `motion` is the
// trial, its `devices` option puts the fingertip devices' magnets on (anything but none), its hand gives
// the side, size and sensor layout. The paper's: "exp1_fixed", "exp1_follow", "exp2_flexion",
// "exp2_abduction", "exp3" (no devices), "exp3_devices" (the devices' dipoles on, device layout).
std::vector<std::string> tracking_experiment_names();
// What `bench tracking` runs without --experiment: all of them but natural_10min_devices (ten minutes
// of simulation per seed and filter; name it to run it).
std::vector<std::string> tracking_default_experiment_names();
// Where the experiment scenes are: $HAPTICD_EXPERIMENTS_DIR, else scenes/experiments below the working
// directory, else the source tree's.
std::string experiments_dir();

struct TrackingConfig {
  std::string experiment = "exp1_fixed";  // a name in experiments_dir(), or a scene file's path
  std::string filter = "gn-cf";           // a fusion filter name, or "exact" (true q_WS, no fusion)
  std::optional<hand::LayoutId> layout;   // unset: the scene's; with devices its device counterpart
  std::optional<HandSide> side;           // unset: the scene's
  uint64_t seed = 1;
  bool calibrate = true;                      // run the three calibration steps (else nominal model)
  double length_error = 0.05;                 // 1σ relative error of the true segment lengths
  bool noise = true;                          // sensor noise and imperfections of the simulated glove
  bool compensate_devices = false;            // remove the devices' predicted field (engine/hand/device_field.h)
  bool gyro_scale = true;                     // calibrate the gyroscopes' scale on a hand rotation (beyond the paper)
  std::optional<double> joint_heading_tau_s;  // joint-constraint heading; unset: hand::default_joint_heading_tau_s
  fusion::ParamMap params;                    // filter parameters (defaults of the filter otherwise)
  // The sensor calibration estimated through the data-driven routine (engine/calibrate/routine.h: gyro
  // bias, magnetometer ellipsoid and axis alignment, gyro scale, zero pose, pinches) instead of taken as
  // ideal from the simulator (the accelerometer's stays ideal: the routine has no static-poses step yet).
  bool estimate_sensor_calibration = false;
  double glove_rate_hz = 0.0;                  // the simulated glove's frame rate; 0 = its default (1 kHz)
  std::optional<double> mag_hard_iron_uT;      // magnetometer offset per axis, 1σ (simulator default 3 µT)
  std::optional<double> mag_soft_iron;         // magnetometer gain and cross-axis, 1σ (default 0.02 / 0.01)
  std::optional<double> mag_misalignment_deg;  // magnetometer chip turned against the MPU6050 (default 0)
  // The glove's accelerometer and gyroscope ranges (the counts saturate at them, the host decodes with
  // them); unset: the simulator's, the paper's ±2 g, ±250 °/s. The firmware's defaults: ±4 g, ±2000 °/s.
  std::optional<SensorRanges> ranges;
};

struct TrackingResult {
  std::string experiment, layout, filter;
  bool devices = false;
  bool device_compensation = false;           // the devices' field was predicted and removed
  bool gyro_scale = false;                    // the gyroscopes' scale and cross-axis were calibrated
  bool sensor_calibration_estimated = false;  // through the routine (TrackingConfig)
  double glove_rate_hz = 0.0;
  SensorRanges ranges;                   // the simulated glove's
  double mag_hard_iron_error_uT = 0.0;   // largest |fitted − true| magnetometer offset over the sensors (estimated)
  double mag_alignment_error_deg = 0.0;  // largest residual rotation of fitted·true magnetometer map (estimated)
  double gyro_T_error_before = 0.0;      // largest entry of |T_true − I| over the sensors (simulated chips)
  double gyro_T_error_after = 0.0;       // largest entry of |T_fit·T_true − I| after the scale step
  int gyro_scale_refused = 0;            // sensors whose scale fit was refused (identity kept)
  double palm_heading_fix_deg = 0.0;     // the palm mount's heading correction (step 2b)
  double joint_heading_tau_s = 0.0;      // joint-constraint heading correction used (0 = off)
  uint64_t seed = 0;
  double joint_rmse_deg = 0.0;            // over tracked joints and the experiment's samples
  double joint_max_dev_deg = 0.0;         // max |Δestimate − Δtruth| from the experiment's first sample
  double trial_s = 0.0;                   // the trial's length (after the calibration script)
  double joint_rmse_first_min_deg = 0.0;  // trials of two minutes or more: joint RMSE of the first minute …
  double joint_rmse_last_min_deg = 0.0;   // … and of the last (drift: last − first)
  double tip_rmse_mm = 0.0;               // fingertips of tracked digits, palm frame
  double index_tip_rmse_mm = 0.0;         // index fingertip, palm frame (Exp. 2's figure)
  double tip_world_rmse_mm = 0.0;         // fingertips in W (palm orientation from the palm sensor)
  double palm_rmse_deg = 0.0;             // palm orientation error
  // with a simulated VR tracker on the hand (90 Hz, 20 ms latency, 0.5 mm / 0.1° noise) fused with the
  // palm sensor (engine/hand/tracker_fusion.h): fingertips in W (palm pose fused), the palm's orientation
  double tip_world_tracker_rmse_mm = 0.0;
  double palm_tracker_rmse_deg = 0.0;
  double length_rmse_mm_before = 0.0;  // segment length error of the model before / after step 3
  double length_rmse_mm_after = 0.0;
  bool link_fit_ok = false;
  double link_condition = 0.0;
  int pinch_samples = 0;
  double link_gap_before_mm = 0.0;  // rms thumb–finger gap over the pinch samples
  double link_gap_after_mm = 0.0;
  double clamped_fraction = 0.0;  // samples with any joint clamped
  double max_twist_deg = 0.0;     // largest discarded twist (diagnostic)
  int samples = 0;
  double sim_duration_s = 0.0;
};

// Throws InputError for an unknown experiment or filter.
TrackingResult run_tracking_experiment(const TrackingConfig& config);

std::string to_json_line(const TrackingResult& r);
// Over seeds of one experiment and filter: the means, and the worst joint deviation.
std::string summary_json_line(const std::vector<TrackingResult>& runs);

// The calibration script on the simulated glove (flat and still, zero pose, pinches with the fingers
// moving), with the scene's filter: what `hapticd calibrate` does for `glove: {driver: sim}`.
// scene: the scene's compiled Model (hand, filter and its parameters per sensor, joint heading); the
// sensor calibration is the simulator's own (ideal, as in bench tracking).
hand::HandCalibration calibrate_simulated(const loop::Model& scene, uint64_t seed,
                                          hand::LinkLengthResult* fit = nullptr);

// The calibration routine's poses (engine/calibrate/README.md) performed on the simulated glove, written
// as a raw glove log (glove.raw) at rate_hz, one frame per tick: what a user recording the routine with a
// real glove gets, for `hapticd calibrate --glove replay:FILE`. The errors are the simulator's defaults.
void write_routine_recording(const std::string& path, const hand::HandModel& nominal, uint64_t seed, double rate_hz);

}  // namespace hapticd::experiments

// Ground truth in a recording (truth.bin, written with the simulated glove; engine/record/README.md
// "Ground truth"): the estimate's error against it, tick by tick. Each truth column has the name of the
// ticks.bin column it is the truth of; rows pair by their `tick`. `hapticd plot` draws the errors
// (truth_joint_error.png, truth_fingertip_error.png, truth_sensor_error.png).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "engine/core/finger.h"
#include "engine/record/log_file.h"

namespace hapticd::record {

struct TruthErrors {
  std::vector<double> t_s;  // ticks.bin's time of each paired row
  // digits scored in `joint_rms_all_deg` (resolved.json hand.tracked_digits; all five when not given)
  std::array<bool, kNumFingers> tracked{};
  // per digit: RMS over its 4 joint angles of (estimate − truth), degrees
  std::array<std::vector<double>, kNumFingers> joint_rms_deg{};
  std::vector<double> joint_rms_all_deg;  // RMS over the joints of the tracked digits, degrees
  // per finger: |p_P_tip estimate − truth| in the palm frame P, millimetres
  std::array<std::vector<double>, kNumFingers> tip_error_mm{};
  // per sensor: rotation angle between the fused q_WS and the true one, degrees
  std::vector<std::vector<double>> sensor_error_deg;
  // RMS over the run of each series above (finite samples only; NaN when none)
  std::array<double, kNumFingers> joint_rms_run_deg{}, tip_rms_run_mm{};
  double joint_rms_all_run_deg = 0.0;
  std::vector<double> sensor_rms_run_deg;
};

// Pairs ticks and truth rows by `tick` and computes the errors. A tick whose hand was not tracked
// (`hand_valid` 0) or whose truth is missing (NaN) gives NaN. Columns absent from either log leave
// their series empty. Throws InputError when either log has no `tick` column.
TruthErrors truth_errors(const Log& ticks, const Log& truth, const std::array<bool, kNumFingers>& tracked);

}  // namespace hapticd::record

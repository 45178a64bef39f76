// The paper's three calibration steps (§III-B), off the real-time path.
//  (1) hand flat and still: gyroscope bias per sensor from ≥ 200 samples; a window that was not still
//      is refused (engine/fusion/calibration.h fit_gyro_bias, run by engine/calibrate/hand_calibrator.h).
//  (2) zero pose (same posture): a mount (offset) quaternion per sensor, so every joint reads zero;
//      the palm mount is levelled so that the flat palm's z is vertical (heading cannot be observed).
//  (3) link lengths from thumb–finger pinch poses: linear least squares (fingertips are linear in the
//      segment lengths for given joint angles) so that the pinching fingertips meet, regularised toward
//      the current (anthropometric) lengths as much as the angles' error calls for, with a conditioning
//      check.
#pragma once

#include <array>
#include <span>
#include <string>

#include "engine/hand/hand_model.h"
#include "engine/hand/joints.h"

namespace hapticd::hand {

// Step 1 (gyroscope bias from a still window, refused when it moved) is engine/fusion's
// fit_gyro_bias; engine/calibrate/hand_calibrator.h runs the three steps over raw glove frames.

// ---- step 2 -------------------------------------------------------------------------------------

// Sign-aligned mean of unit quaternions (good for a still window).
Quat average_quaternions(std::span<const Quat> qs);

// Sets every sensor's mount in model.layout from the sensor orientations at the zero pose (hand flat,
// all joints zero): q_GS = (q_WP(0) ⊗ q_PG(0))* ⊗ q_WS(0), after levelling the palm mount.
void calibrate_zero_pose(HandModel& model, const Quat* q_WS_zero);

// Step 2b (beyond the paper): the palm mount's heading on the hand, which the zero pose cannot observe
// (hand flat). A mount yawed by δ tilts every finger's flexion axis by δ, so a flexed finger shows a
// twist at its base joint that the Ry·Rz joint cannot have. Over samples with fingers flexed (the pinch
// samples: orientations and which finger pinched; thumb samples are ignored), the δ that minimises that
// twist is the mount's heading error: searched on a 0.05° grid within ±8°, applied (palm mount turned,
// zero-pose mounts recomputed from q_WS_zero) only when it removes at least a third of the twist.
// Returns δ (rad; 0 when not applied).
double calibrate_palm_heading(HandModel& model, const Quat* q_WS_zero,
                              std::span<const std::array<Quat, kMaxSensors>> q_WS_samples,
                              std::span<const Finger> fingers);

// ---- step 3 -------------------------------------------------------------------------------------

struct PinchSample {
  Finger finger = Finger::kIndex;  // the finger pinched against the thumb
  JointAngles q{};                 // joint angles estimated during the pinch
};

struct LinkLengthParams {
  // The starting lengths' relative spread (1σ): the prior of the fit's second pass, which weighs it
  // against the gap the first pass leaves (calibration.cpp). 5 %: anthropometric models against
  // measured hands (Buchholz et al. 1992; bench tracking's --length-error default).
  double length_spread = 0.05;
  double min_prior_weight = 1e-3;  // the first pass's uniform regularisation (dimensionless, relative to the data)
  double max_condition = 1e4;      // refuse the fit above this condition number of the data matrix
  double max_gap_after_m = 0.003;  // refuse when the fingertips still miss by more (rms): bad angles
  double max_change = 0.25;        // refuse a length that moves more than this fraction from the start
};

struct LinkLengthResult {
  bool ok = false;  // fit accepted (well conditioned, enough samples)
  std::string reason;
  std::array<std::array<double, kSegmentsPerDigit>, kNumFingers> length_m{};
  double condition_number = 0.0;       // of the columns the pinches touch
  double residual_rms_before_m = 0.0;  // fingertip gap with the starting lengths
  double residual_rms_after_m = 0.0;
  int samples = 0;
};

LinkLengthResult calibrate_link_lengths(const HandModel& model, std::span<const PinchSample> samples,
                                        const LinkLengthParams& params = {});
// Writes accepted lengths into the model.
void apply_link_lengths(HandModel& model, const LinkLengthResult& result);

// Moves the thumb's joints (within Table I, IP coupled if the model says so) so that its tip meets the
// tip of `finger`; the other joints of q are kept. Returns the remaining gap (m). Damped Gauss–Newton.
double solve_thumb_pinch(const HandModel& model, Finger finger, JointAngles& q, int iterations = 100);

// ---- calibration file ---------------------------------------------------------------------------

inline std::array<Mat3, kMaxSensors> identity_matrices() {
  std::array<Mat3, kMaxSensors> a;
  a.fill(Mat3::Identity());
  return a;
}

// What `hapticd calibrate` writes and `run` loads (JSON: see README.md).
struct HandCalibration {
  HandSide side = HandSide::kRight;
  LayoutId layout = LayoutId::kPaper12;
  double hand_length_m = 0.190;
  double hand_breadth_m = 0.085;
  std::array<std::array<double, kSegmentsPerDigit>, kNumFingers> length_m{};
  int sensor_count = 0;
  std::array<Quat, kMaxSensors> q_GS{};  // mount of each sensor on its segment
  std::array<Vec3, kMaxSensors> gyro_bias_rad_s{};
  std::array<Mat3, kMaxSensors> gyro_T = identity_matrices();  // scale/cross-axis (fusion::fit_gyro_matrix)
  double link_condition_number = 0.0;
  double link_residual_rms_m = 0.0;
};

HandCalibration calibration_from_model(const HandModel& model);
// Lengths and mounts into the model; throws InputError if side/layout do not match.
void apply_calibration(HandModel& model, const HandCalibration& cal);
void write_calibration_json(const std::string& path, const HandCalibration& cal);
// Throws InputError (file:line:column where known) on bad content.
HandCalibration read_calibration_json(const std::string& path);

}  // namespace hapticd::hand

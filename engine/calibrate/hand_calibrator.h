// The hand calibration session shared by `hapticd calibrate` (guided prompts with a real glove, a
// script with the simulated one) and `hapticd bench tracking`: raw frames in, the paper's three steps
// (engine/hand/calibration.h, gyro bias with engine/fusion's fit) out. Off the real-time path.
//
// Every frame runs the loop's own tick (engine/loop/step.h) on the calibrator's Model/Data: step_sense,
// then the calibrator observes Data at the seam (the calibrated samples of the still and turning steps,
// the joints of the zero pose and the pinches), then step_act. Between ticks it changes its Model: the
// gyroscope bias and scale, the mounts, the link lengths.
//
// Use: feed every frame with add(); between frames call the step functions in order:
//   flat and still:  begin_still() … add() … end_still()      → gyro bias per sensor, filters restarted
//                    begin_zero()  … add() … end_zero()       → mounts (zero pose)
//   hand turned:     begin_rotate() … add() … end_rotate()    → gyro scale/cross-axis per sensor (optional,
//                                                              beyond the paper), filters restarted
//   pinches:         begin_pinch(f) … add() … end_pinch()     (repeat per finger / posture)
//                    fit_links()                              → link lengths
#pragma once

#include <string>
#include <vector>

#include "engine/core/glove_frame.h"
#include "engine/fusion/calibration.h"
#include "engine/hand/calibration.h"
#include "engine/hand/device_field.h"
#include "engine/loop/data.h"
#include "engine/loop/model.h"

namespace hapticd::calibrate {

// A loop Model for a glove and hand without a scene (benchmarks, the simulated calibration): the loop
// part at `rate_hz`, the hand, the per-sensor calibration and filters; no colliders, no devices. The
// joint-constraint heading is off (set Model::joint_heading_tau_s to turn it on).
loop::Model make_glove_model(const hand::HandModel& hand, fusion::FusionModel fusion, double rate_hz);

class HandCalibrator {
 public:
  // model: the glove and hand to calibrate (loop::compile of a scene, or make_glove_model). Its fusion
  // part is the glove's sensor calibration (counts → SI) and filter per sensor; the calibrator replaces
  // the gyro bias (and scale), the mounts and the link lengths. Its joint heading tau is used outside
  // the still step (set_heading_constraint_tau overrides it).
  explicit HandCalibrator(loop::Model model);

  // One raw frame, one tick: dt from the glove's clock (the nominal period for the first frame).
  void add(const GloveFrame& frame);
  // The fingertip devices' magnets (default: the Model's). Its zero-pose reference follows the calibration.
  void set_device_field(const hand::DeviceFieldModel& field);
  // Joint-constraint heading correction (engine/hand/heading_constraint.h): time constant, 0 = off.
  void set_heading_constraint_tau(double tau_s) { heading_tau_s_ = tau_s; }
  // Feeds true orientations in place of the fused ones (tests and the "exact" benchmark filter): the
  // tick runs from the hand stage on.
  void add_orientations(const Quat* q_WS);

  void begin_still();
  // Throws InputError if a sensor was not still (the reason names the sensor). p.min_samples: the
  // caller's window in seconds times the frame rate (engine/calibrate/routine.h).
  void end_still(const fusion::GyroBiasParams& p = {});
  void begin_rotate();
  // Sensors whose fit was refused keep their previous scale; the returned lines name them and say why
  // (a magnetometer not calibrated, or saturating next to a device's motor).
  // fit_magnetometers: first fits each magnetometer's hard and soft iron to the turn (the ellipsoid fit,
  // "in place": the devices' steady field is part of the hard iron), then, when the gyroscope fit is
  // accepted, splits its rotation off (polar decomposition T = U·P) as the magnetometer-to-gyroscope
  // axis alignment: mag_S ← Uᵀ·mag_S, gyr_T ← P. A refused magnetometer fit keeps the previous one.
  std::vector<std::string> end_rotate(bool fit_magnetometers = false);
  void begin_zero();
  void end_zero();
  void begin_pinch(Finger finger, int every_n_frames = 20);
  void end_pinch();
  // Applies the lengths when the fit is accepted; first corrects the palm mount's heading from the pinch
  // samples (fit_palm_heading).
  hand::LinkLengthResult fit_links();
  double palm_heading_rad() const { return palm_heading_rad_; }  // the correction fit_links applied

  const loop::Model& loop_model() const { return m_; }
  const loop::Data& loop_data() const { return d_; }
  const hand::HandModel& model() const { return m_.hand; }
  const fusion::FusionModel& fusion_model() const { return m_.fusion; }
  fusion::FusionData& fusion_data() { return d_.fusion; }
  const hand::HandData& hand_data() const { return d_.hand; }
  const std::array<Quat, kMaxSensors>& q_WS() const { return d_.hand.q_WS; }
  hand::HandCalibration result() const;
  int pinch_samples() const { return static_cast<int>(pinches_.size()); }
  std::uint64_t frames() const { return d_.glove_frames_total; }

 private:
  enum class Phase { kNone, kStill, kRotate, kZero, kPinch };
  void begin_tick();
  void observe_sensors();  // at the seam: the still and turning steps' calibrated samples
  void observe_hand();     // after the hand stage: the zero pose and pinch samples
  void restart_filters();

  loop::Model m_;
  loop::Data d_;
  double heading_tau_s_ = 0.0;
  Phase phase_ = Phase::kNone;
  std::vector<std::vector<Vec3>> gyr_, acc_;
  std::vector<std::vector<Quat>> zero_;
  std::vector<std::vector<fusion::GyroRotationSample>> rotation_;
  std::vector<std::vector<Vec3>> mag_raw_uT_;  // the turn's magnetometer samples, uncalibrated (counts × scale)
  uint64_t first_glove_time_us_ = 0;
  bool have_glove_time_ = false;
  std::array<Mat3, kMaxSensors> previous_gyr_T_ = hand::identity_matrices();  // kept when a fit is refused
  std::vector<hand::PinchSample> pinches_;
  std::vector<std::array<Quat, kMaxSensors>> pinch_q_WS_;  // the orientations behind each pinch sample
  std::array<Quat, kMaxSensors> zero_mean_{};              // zero-pose mean orientations (end_zero)
  bool zero_done_ = false;
  double palm_heading_rad_ = 0.0;
  double fit_palm_heading();
  Finger pinch_finger_ = Finger::kIndex;
  int pinch_every_ = 20, frame_count_ = 0;
  hand::LinkLengthResult last_fit_{};
  bool have_fit_ = false;
};

}  // namespace hapticd::calibrate

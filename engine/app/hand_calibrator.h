// The hand calibration session shared by `hapticd calibrate` (guided prompts with a real glove, a
// script with the simulated one) and `hapticd bench tracking`: raw frames in, the paper's three steps
// (engine/hand/calibration.h, gyro bias with engine/fusion's fit) out. Off the real-time path.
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
#include "engine/fusion/fuse_stage.h"
#include "engine/hand/calibration.h"
#include "engine/hand/device_field.h"
#include "engine/hand/heading_constraint.h"
#include "engine/hand/joints.h"

namespace hapticd::app {

class HandCalibrator {
 public:
  // fusion: the glove's sensor calibration (counts → SI) and filter per sensor; its gyro bias is replaced.
  HandCalibrator(const hand::HandModel& nominal, fusion::FusionModel fusion);

  // One raw frame: calibrate, remove the devices' field (if set), fuse, joint heading (if set), hand.
  void add(const GloveFrame& frame, double dt_s);
  // The fingertip devices' magnets (default: none). Its zero-pose reference follows the calibration.
  void set_device_field(const hand::DeviceFieldModel& field);
  // Joint-constraint heading correction (engine/hand/heading_constraint.h): time constant, 0 = off.
  void set_heading_constraint_tau(double tau_s) { heading_tau_s_ = tau_s; }
  // Feeds true orientations instead of frames (tests and the "exact" benchmark filter).
  void add_orientations(const Quat* q_WS);

  void begin_still();
  void end_still();   // throws InputError if a sensor was not still (the reason names the sensor)
  void begin_rotate();
  // Sensors whose fit was refused keep their previous scale; the returned lines name them and say why
  // (a magnetometer not calibrated, or saturating next to a device's motor).
  std::vector<std::string> end_rotate();
  void begin_zero();
  void end_zero();
  void begin_pinch(Finger finger, int every_n_frames = 20);
  void end_pinch();
  // Applies the lengths when the fit is accepted; first corrects the palm mount's heading from the pinch
  // samples (fit_palm_heading).
  hand::LinkLengthResult fit_links();
  double palm_heading_rad() const { return palm_heading_rad_; }  // the correction fit_links applied

  const hand::HandModel& model() const { return model_; }
  const fusion::FusionModel& fusion_model() const { return fm_; }
  fusion::FusionData& fusion_data() { return fd_; }
  const hand::HandData& hand_data() const { return hd_; }
  const std::array<Quat, kMaxSensors>& q_WS() const { return q_WS_; }
  hand::HandCalibration result() const;
  int pinch_samples() const { return static_cast<int>(pinches_.size()); }

 private:
  enum class Phase { kNone, kStill, kRotate, kZero, kPinch };
  hand::HandModel model_;
  fusion::FusionModel fm_;
  fusion::FusionData fd_;
  hand::HandData hd_;
  hand::DeviceFieldModel device_field_{};
  std::array<Vec3, kMaxSensors> dB_S_uT_{};
  double heading_tau_s_ = 0.0;
  std::array<Quat, kMaxSensors> q_WS_{};
  Phase phase_ = Phase::kNone;
  std::vector<std::vector<Vec3>> gyr_, acc_;
  std::vector<std::vector<Quat>> zero_;
  std::vector<std::vector<fusion::GyroRotationSample>> rotation_;
  std::array<Mat3, kMaxSensors> previous_gyr_T_ = hand::identity_matrices();  // kept when a fit is refused
  std::vector<hand::PinchSample> pinches_;
  std::vector<std::array<Quat, kMaxSensors>> pinch_q_WS_;  // the orientations behind each pinch sample
  std::array<Quat, kMaxSensors> zero_mean_{};             // zero-pose mean orientations (end_zero)
  bool zero_done_ = false;
  double palm_heading_rad_ = 0.0;
  double fit_palm_heading();
  Finger pinch_finger_ = Finger::kIndex;
  int pinch_every_ = 20, frame_count_ = 0;
  hand::LinkLengthResult last_fit_{};
  bool have_fit_ = false;
};

}  // namespace hapticd::app

#include "engine/app/hand_calibrator.h"


#include "engine/core/error.h"
#include "engine/fusion/calibration.h"
#include "engine/loop/stages.h"

namespace hapticd::app {

HandCalibrator::HandCalibrator(const hand::HandModel& nominal, fusion::FusionModel fusion)
    : model_(nominal), fm_(std::move(fusion)) {
  const auto n = static_cast<size_t>(model_.layout.count);
  gyr_.resize(n);
  acc_.resize(n);
  zero_.resize(n);
  rotation_.resize(n);
  fusion::make_fusion_data(fm_, fd_);
}

void HandCalibrator::set_device_field(const hand::DeviceFieldModel& field) {
  device_field_ = field;
  hand::update_device_field_reference(model_, device_field_);
}

void HandCalibrator::add(const GloveFrame& frame, double dt_s) {
  fusion::calibrate_step(fm_, fd_, frame);
  if (device_field_.magnet_count > 0 && frame_count_ > 0) {  // the pose of the previous frame
    hand::device_field_change_S_uT(model_, device_field_, hd_.pose, nullptr, dB_S_uT_.data());
    for (int i = 0; i < model_.layout.count; ++i) {
      auto& d = fd_.sensors[static_cast<size_t>(i)];
      if (d.mag_fresh) d.mag_uT -= dB_S_uT_[static_cast<size_t>(i)];
    }
  }
  if (phase_ == Phase::kStill) {
    for (size_t i = 0; i < gyr_.size(); ++i) {
      if (!fd_.sensors[i].imu_fresh) continue;
      gyr_[i].push_back(fd_.sensors[i].gyr_rad_s);
      acc_[i].push_back(fd_.sensors[i].acc_m_s2);
    }
  } else if (phase_ == Phase::kRotate) {
    for (size_t i = 0; i < rotation_.size(); ++i) {
      const auto& d = fd_.sensors[i];
      rotation_[i].push_back({d.gyr_rad_s, d.mag_uT, d.present && d.mag_fresh, d.present && d.imu_fresh ? dt_s : 0.0});
    }
  }
  fusion::fuse_step(fm_, fd_, dt_s);
  // joint-constraint heading, not while the bias is fitted. It also runs before the zero pose, through the
  // nominal mounts, and so hides part of their yaw error from end_zero; starting it only after end_zero
  // was measured worse in bench tracking (exp3_devices, robust: 33° mean against 7.4°, one seed diverging),
  // which we do not understand yet.
  for (int i = 0; i < model_.layout.count; ++i) q_WS_[static_cast<size_t>(i)] = fd_.sensors[static_cast<size_t>(i)].q_WS;
  if (heading_tau_s_ > 0.0 && phase_ != Phase::kStill) loop::apply_joint_heading(model_, dt_s, heading_tau_s_, fd_, q_WS_.data());
  add_orientations(q_WS_.data());
}

void HandCalibrator::add_orientations(const Quat* q_WS) {
  for (int i = 0; i < model_.layout.count; ++i) q_WS_[static_cast<size_t>(i)] = q_WS[i];
  hand::hand_step(model_, hd_, q_WS_.data());
  ++frame_count_;
  if (phase_ == Phase::kZero) {
    for (size_t i = 0; i < zero_.size(); ++i) zero_[i].push_back(q_WS_[i]);
  } else if (phase_ == Phase::kPinch && frame_count_ % pinch_every_ == 0) {
    pinches_.push_back({pinch_finger_, hd_.q});
    pinch_q_WS_.push_back(q_WS_);
  }
}

void HandCalibrator::begin_still() {
  for (auto& v : gyr_) v.clear();
  for (auto& v : acc_) v.clear();
  phase_ = Phase::kStill;
}

void HandCalibrator::end_still() {
  phase_ = Phase::kNone;
  if (gyr_.empty() || gyr_[0].empty()) return;  // orientations fed directly: nothing to fit
  for (size_t i = 0; i < gyr_.size(); ++i) {
    try {
      fm_.sensors[i].calibration.gyr_bias_rad_s = fusion::fit_gyro_bias(gyr_[i], acc_[i]);
    } catch (const InputError& e) {
      throw InputError("sensor " + std::to_string(i) + " (" +
                       std::string(hand::segment_name(model_.layout.sensors[i].segment)) + "): " + e.what());
    }
  }
  // restart the filters with the bias removed
  fd_ = fusion::FusionData{};
  fusion::make_fusion_data(fm_, fd_);
}

void HandCalibrator::begin_rotate() {
  for (auto& v : rotation_) v.clear();
  for (size_t i = 0; i < fm_.sensors.size(); ++i) {
    previous_gyr_T_[i] = fm_.sensors[i].calibration.gyr_T;
    fm_.sensors[i].calibration.gyr_T = Mat3::Identity();  // fit against the raw scale
  }
  phase_ = Phase::kRotate;
}

std::vector<std::string> HandCalibrator::end_rotate() {
  phase_ = Phase::kNone;
  std::vector<std::string> refused;
  if (rotation_.empty() || rotation_[0].empty()) return refused;  // orientations fed directly: nothing to fit
  for (size_t i = 0; i < rotation_.size(); ++i) {
    const std::string who = "sensor " + std::to_string(i) + " (" + std::string(hand::segment_name(model_.layout.sensors[i].segment)) + ")";
    const fusion::SensorCalibration& c = fm_.sensors[i].calibration;
    if (!c.mag_in_place && !(c.mag_field_uT > 0.0)) {  // hard iron would bias the fit
      fm_.sensors[i].calibration.gyr_T = previous_gyr_T_[i];
      refused.push_back(who + ": its magnetometer is not calibrated (the gyroscope-scale fit needs it)");
      continue;
    }
    const fusion::GyroMatrixResult r = fusion::fit_gyro_matrix(rotation_[i]);
    if (!r.ok) {
      fm_.sensors[i].calibration.gyr_T = previous_gyr_T_[i];
      refused.push_back(who + ": " + r.reason);
      continue;
    }
    fm_.sensors[i].calibration.gyr_T = r.T;
  }
  // restart the filters: what they integrated with the uncorrected scale is gone
  fd_ = fusion::FusionData{};
  fusion::make_fusion_data(fm_, fd_);
  return refused;
}

void HandCalibrator::begin_zero() {
  for (auto& v : zero_) v.clear();
  phase_ = Phase::kZero;
}

void HandCalibrator::end_zero() {
  phase_ = Phase::kNone;
  if (zero_.empty() || zero_[0].empty()) throw InputError("zero pose: no samples");
  std::array<Quat, kMaxSensors>& mean = zero_mean_;
  for (size_t i = 0; i < zero_.size(); ++i) mean[i] = hand::average_quaternions(zero_[i]);
  hand::calibrate_zero_pose(model_, mean.data());
  zero_done_ = true;
  hand::update_device_field_reference(model_, device_field_);
}

void HandCalibrator::begin_pinch(Finger finger, int every_n_frames) {
  pinch_finger_ = finger;
  pinch_every_ = std::max(1, every_n_frames);
  phase_ = Phase::kPinch;
}

void HandCalibrator::end_pinch() { phase_ = Phase::kNone; }

double HandCalibrator::fit_palm_heading() {
  if (pinch_q_WS_.size() < 20 || !zero_done_) return 0.0;
  std::vector<Finger> fingers;
  fingers.reserve(pinches_.size());
  for (const hand::PinchSample& p : pinches_) fingers.push_back(p.finger);
  const double delta = hand::calibrate_palm_heading(model_, zero_mean_.data(), pinch_q_WS_, fingers);
  if (delta == 0.0) return 0.0;
  // the pinch joint angles follow the new mounts
  Quat q_WP;
  hand::JointDiagnostics diag;
  for (size_t k = 0; k < pinches_.size(); ++k) hand::estimate_joints(model_, pinch_q_WS_[k].data(), pinches_[k].q, q_WP, diag);
  hand::update_device_field_reference(model_, device_field_);
  return delta;
}

hand::LinkLengthResult HandCalibrator::fit_links() {
  palm_heading_rad_ = fit_palm_heading();
  last_fit_ = hand::calibrate_link_lengths(model_, pinches_);
  have_fit_ = true;
  hand::apply_link_lengths(model_, last_fit_);
  hand::update_device_field_reference(model_, device_field_);
  return last_fit_;
}

hand::HandCalibration HandCalibrator::result() const {
  hand::HandCalibration c = hand::calibration_from_model(model_);
  for (int i = 0; i < model_.layout.count; ++i) {
    c.gyro_bias_rad_s[static_cast<size_t>(i)] = fm_.sensors[static_cast<size_t>(i)].calibration.gyr_bias_rad_s;
    c.gyro_T[static_cast<size_t>(i)] = fm_.sensors[static_cast<size_t>(i)].calibration.gyr_T;
  }
  if (have_fit_) {
    c.link_condition_number = last_fit_.condition_number;
    c.link_residual_rms_m = last_fit_.residual_rms_after_m;
  }
  return c;
}

}  // namespace hapticd::app

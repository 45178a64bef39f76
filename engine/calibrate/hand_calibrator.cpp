#include "engine/calibrate/hand_calibrator.h"

#include <Eigen/Dense>

#include "engine/core/error.h"
#include "engine/fusion/calibration.h"
#include "engine/loop/step.h"

namespace hapticd::calibrate {

namespace {
// the magnetometer chip's axes against the MPU6050's: a board assembled with care is within a few degrees
constexpr double kMaxMagAlignment_rad = 0.2;  // ≈ 11°
}  // namespace

loop::Model make_glove_model(const hand::HandModel& hand, fusion::FusionModel fusion, double rate_hz) {
  loop::LoopParams lp;
  lp.rate_hz = rate_hz;
  lp.clock = loop::ClockKind::kOffline;
  lp.duration_s = 0.0;
  loop::Model m = loop::compile(lp);
  m.fusion = std::move(fusion);
  m.fusion.nominal_dt_s = m.dt_s;
  m.hand = hand;
  m.hand_tracked = m.fusion.sensor_count > 0;
  return m;
}

HandCalibrator::HandCalibrator(loop::Model model)
    : m_(std::move(model)), d_(loop::make_data(m_)), heading_tau_s_(m_.joint_heading_tau_s) {
  const auto n = static_cast<size_t>(m_.hand.layout.count);
  gyr_.resize(n);
  acc_.resize(n);
  zero_.resize(n);
  rotation_.resize(n);
  mag_raw_uT_.resize(n);
}

void HandCalibrator::set_device_field(const hand::DeviceFieldModel& field) {
  m_.device_field = field;
  hand::update_device_field_reference(m_.hand, m_.device_field);
}

void HandCalibrator::begin_tick() {
  d_.tick = d_.glove_frames_total;
  d_.t_s = static_cast<double>(d_.tick) * m_.dt_s;  // add() replaces it with the glove's clock
  d_.command_count = 0;
  // the joint-constraint heading does not run while the bias is fitted. It also runs before the zero
  // pose, through the nominal mounts, and so hides part of their yaw error from end_zero; starting it
  // only after end_zero was measured worse in bench tracking (exp3_devices, robust: 33° mean against
  // 7.4°, one seed diverging), which we do not understand yet.
  m_.joint_heading_tau_s = phase_ == Phase::kStill ? 0.0 : heading_tau_s_;
}

void HandCalibrator::add(const GloveFrame& frame) {
  begin_tick();
  // the session's time is the glove's: frames at any rate, whatever the loop rate of the scene
  if (!have_glove_time_) first_glove_time_us_ = frame.glove_time_us;
  have_glove_time_ = true;
  if (frame.glove_time_us >= first_glove_time_us_)
    d_.t_s = 1e-6 * static_cast<double>(frame.glove_time_us - first_glove_time_us_);
  d_.glove_frames[0] = frame;
  d_.glove_frame_count = 1;
  ++d_.glove_frames_total;
  loop::step_sense(m_, d_);
  observe_sensors();
  observe_hand();
  loop::step_act(m_, d_);
}

void HandCalibrator::add_orientations(const Quat* q_WS) {
  begin_tick();
  d_.glove_frame_count = 0;
  ++d_.glove_frames_total;
  for (int i = 0; i < m_.hand.layout.count; ++i) d_.hand.q_WS[static_cast<size_t>(i)] = q_WS[i];
  loop::stage_hand(m_, d_);
  observe_hand();
  loop::step_act(m_, d_);
}

void HandCalibrator::observe_sensors() {
  const double dt_s = d_.fusion.frame_count > 0 ? d_.fusion.frame_dt_s[0] : m_.dt_s;
  if (phase_ == Phase::kStill) {
    for (size_t i = 0; i < gyr_.size(); ++i) {
      const fusion::SensorFusionData& s = d_.fusion.sensors[i];
      if (!s.imu_fresh) continue;
      gyr_[i].push_back(s.gyr_rad_s);
      acc_[i].push_back(s.acc_m_s2);
    }
  } else if (phase_ == Phase::kRotate) {
    for (size_t i = 0; i < rotation_.size(); ++i) {
      const fusion::SensorFusionData& s = d_.fusion.sensors[i];
      const bool mag = s.present && s.mag_fresh && s.mag_uT.allFinite();
      rotation_[i].push_back({s.gyr_rad_s, s.mag_uT, mag, s.present && s.imu_fresh ? dt_s : 0.0});
      if (mag) {  // back to counts × scale: the calibration is linear
        const fusion::SensorCalibration& c = m_.fusion.sensors[i].calibration;
        mag_raw_uT_[i].push_back(c.mag_S.inverse() * s.mag_uT + c.mag_hard_iron_uT);
      }
    }
  }
}

void HandCalibrator::observe_hand() {
  ++frame_count_;
  if (phase_ == Phase::kZero) {
    for (size_t i = 0; i < zero_.size(); ++i) zero_[i].push_back(d_.hand.q_WS[i]);
  } else if (phase_ == Phase::kPinch && frame_count_ % pinch_every_ == 0) {
    pinches_.push_back({pinch_finger_, d_.hand.q});
    pinch_q_WS_.push_back(d_.hand.q_WS);
  }
}

// What the filters integrated under the previous calibration is gone; the glove's clock restarts too.
void HandCalibrator::restart_filters() {
  d_.fusion = fusion::FusionData{};
  fusion::make_fusion_data(m_.fusion, d_.fusion);
}

void HandCalibrator::begin_still() {
  for (auto& v : gyr_) v.clear();
  for (auto& v : acc_) v.clear();
  phase_ = Phase::kStill;
}

void HandCalibrator::end_still(const fusion::GyroBiasParams& p) {
  phase_ = Phase::kNone;
  if (gyr_.empty() || gyr_[0].empty()) return;  // orientations fed directly: nothing to fit
  for (size_t i = 0; i < gyr_.size(); ++i) {
    try {
      m_.fusion.sensors[i].calibration.gyr_bias_rad_s = fusion::fit_gyro_bias(gyr_[i], acc_[i], p);
    } catch (const InputError& e) {
      throw InputError("sensor " + std::to_string(i) + " (" +
                       std::string(hand::segment_name(m_.hand.layout.sensors[i].segment)) + "): " + e.what());
    }
  }
  restart_filters();  // with the bias removed
}

void HandCalibrator::begin_rotate() {
  for (auto& v : rotation_) v.clear();
  for (auto& v : mag_raw_uT_) v.clear();
  for (size_t i = 0; i < m_.fusion.sensors.size(); ++i) {
    previous_gyr_T_[i] = m_.fusion.sensors[i].calibration.gyr_T;
    m_.fusion.sensors[i].calibration.gyr_T = Mat3::Identity();  // fit against the raw scale
  }
  phase_ = Phase::kRotate;
}

std::vector<std::string> HandCalibrator::end_rotate(bool fit_magnetometers) {
  phase_ = Phase::kNone;
  std::vector<std::string> refused;
  if (rotation_.empty() || rotation_[0].empty()) return refused;  // orientations fed directly: nothing to fit
  for (size_t i = 0; i < rotation_.size(); ++i) {
    const std::string who =
        "sensor " + std::to_string(i) + " (" + std::string(hand::segment_name(m_.hand.layout.sensors[i].segment)) + ")";
    bool mag_fitted = false;
    if (fit_magnetometers) {
      fusion::SensorCalibration& c = m_.fusion.sensors[i].calibration;
      try {
        const fusion::MagFitResult mf = fusion::fit_magnetometer(mag_raw_uT_[i]);
        // the turn's samples, calibrated anew for the gyroscope fit
        size_t k = 0;
        for (fusion::GyroRotationSample& s : rotation_[i]) {
          if (s.mag_fresh && k < mag_raw_uT_[i].size()) s.mag_uT = mf.S * (mag_raw_uT_[i][k++] - mf.hard_iron_uT);
        }
        c.mag_hard_iron_uT = mf.hard_iron_uT;
        c.mag_S = mf.S;
        c.mag_field_uT = mf.field_uT;
        c.mag_fit_error = mf.fit_error;
        c.mag_in_place = true;
        mag_fitted = true;
      } catch (const InputError& e) {
        refused.push_back(who + ": " + e.what());
      }
    }
    const fusion::SensorCalibration& c = m_.fusion.sensors[i].calibration;
    if (!c.mag_in_place && !(c.mag_field_uT > 0.0)) {  // hard iron would bias the fit
      m_.fusion.sensors[i].calibration.gyr_T = previous_gyr_T_[i];
      refused.push_back(who + ": its magnetometer is not calibrated (the gyroscope-scale fit needs it)");
      continue;
    }
    // with the magnetometer fitted here its axes' rotation is in T too: the limit applies to T's
    // symmetric part (below), the rotation may reach kMaxMagAlignment_rad
    fusion::GyroMatrixParams gp;
    if (mag_fitted) gp.max_correction = 2.0 * gp.max_correction + kMaxMagAlignment_rad;
    fusion::GyroMatrixResult r = fusion::fit_gyro_matrix(rotation_[i], gp);
    Mat3 U = Mat3::Identity();
    if (r.ok && mag_fitted) {
      // T = U·P: U turns the gyroscope into the magnetometer's axes; the magnetometer is turned instead
      const Eigen::JacobiSVD<Mat3> svd(r.T, Eigen::ComputeFullU | Eigen::ComputeFullV);
      U = svd.matrixU() * svd.matrixV().transpose();
      const double angle = Eigen::AngleAxisd(U).angle();
      const double sym = (U.transpose() * r.T - Mat3::Identity()).cwiseAbs().maxCoeff();
      if (angle > kMaxMagAlignment_rad || sym > fusion::GyroMatrixParams{}.max_correction) {
        r.ok = false;
        r.reason = "gyroscope scale: implausible fit (magnetometer axes " + std::to_string(rad_to_deg(angle)) +
                   " deg from the gyroscope's, largest entry of P - I " + std::to_string(sym) +
                   "); was the field steady?";
      }
    }
    if (!r.ok) {
      m_.fusion.sensors[i].calibration.gyr_T = previous_gyr_T_[i];
      refused.push_back(who + ": " + r.reason);
      continue;
    }
    if (mag_fitted) {
      m_.fusion.sensors[i].calibration.mag_S = U.transpose() * c.mag_S;
      m_.fusion.sensors[i].calibration.gyr_T = U.transpose() * r.T;
    } else {
      m_.fusion.sensors[i].calibration.gyr_T = r.T;
    }
  }
  restart_filters();  // what they integrated with the uncorrected scale is gone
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
  hand::calibrate_zero_pose(m_.hand, mean.data());
  zero_done_ = true;
  hand::update_device_field_reference(m_.hand, m_.device_field);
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
  const double delta = hand::calibrate_palm_heading(m_.hand, zero_mean_.data(), pinch_q_WS_, fingers);
  if (delta == 0.0) return 0.0;
  // the pinch joint angles follow the new mounts
  Quat q_WP;
  hand::JointDiagnostics diag;
  for (size_t k = 0; k < pinches_.size(); ++k)
    hand::estimate_joints(m_.hand, pinch_q_WS_[k].data(), pinches_[k].q, q_WP, diag);
  hand::update_device_field_reference(m_.hand, m_.device_field);
  return delta;
}

hand::LinkLengthResult HandCalibrator::fit_links() {
  palm_heading_rad_ = fit_palm_heading();
  last_fit_ = hand::calibrate_link_lengths(m_.hand, pinches_);
  have_fit_ = true;
  hand::apply_link_lengths(m_.hand, last_fit_);
  hand::update_device_field_reference(m_.hand, m_.device_field);
  return last_fit_;
}

hand::HandCalibration HandCalibrator::result() const {
  hand::HandCalibration c = hand::calibration_from_model(m_.hand);
  for (int i = 0; i < m_.hand.layout.count; ++i) {
    c.gyro_bias_rad_s[static_cast<size_t>(i)] = m_.fusion.sensors[static_cast<size_t>(i)].calibration.gyr_bias_rad_s;
    c.gyro_T[static_cast<size_t>(i)] = m_.fusion.sensors[static_cast<size_t>(i)].calibration.gyr_T;
  }
  if (have_fit_) {
    c.link_condition_number = last_fit_.condition_number;
    c.link_residual_rms_m = last_fit_.residual_rms_after_m;
  }
  return c;
}

}  // namespace hapticd::calibrate

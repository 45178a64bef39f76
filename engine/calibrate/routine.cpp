#include "engine/calibrate/routine.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/core/error.h"
#include "engine/hand/joints.h"

namespace hapticd::calibrate {

const char* routine_step_name(RoutineStep s) {
  switch (s) {
    case RoutineStep::kStill:
      return "still (gyroscope bias)";
    case RoutineStep::kWaitTurn:
      return "waiting for the turn";
    case RoutineStep::kTurn:
      return "turn (magnetometer, gyroscope scale)";
    case RoutineStep::kSettle:
      return "flat again (settling)";
    case RoutineStep::kZero:
      return "zero pose";
    case RoutineStep::kPinch:
      return "pinches (link lengths)";
    case RoutineStep::kDone:
      return "done";
  }
  return "?";
}

CalibrationRoutine::CalibrationRoutine(HandCalibrator& cal, RoutineParams p) : cal_(cal), p_(p) {
  const hand::HandModel& h = cal_.model();
  for (int f = 1; f < kNumFingers; ++f)
    tracked_[static_cast<size_t>(f)] =
        h.joint_sensed[static_cast<size_t>(hand::joint_index(static_cast<Finger>(f), hand::Dof::kMiddleFlexion))];
  cal_.begin_still();
}

void CalibrationRoutine::start_step(RoutineStep s) {
  step_ = s;
  step_t0_s_ = t_s_;
  std::ostringstream os;
  os << "t = " << std::fixed;
  os.precision(2);
  os << t_s_ << " s: " << routine_step_name(s);
  say(os.str());
}

void CalibrationRoutine::add(const GloveFrame& frame) {
  if (step_ == RoutineStep::kDone) return;
  if (!have_t_) {
    t0_us_ = last_us_ = frame.glove_time_us;
    have_t_ = true;
  }
  if (frame.glove_time_us >= last_us_) last_us_ = frame.glove_time_us;  // a clock running back is ignored
  t_s_ = 1e-6 * static_cast<double>(last_us_ - t0_us_);
  ++frames_;
  if (t_s_ > 0.0) rate_hz_ = static_cast<double>(frames_ - 1) / t_s_;
  cal_.add(frame);
  const fusion::FusionData& fd = cal_.loop_data().fusion;
  const int n = cal_.fusion_model().sensor_count;
  for (int i = 0; i < n; ++i) {
    const fusion::SensorFusionData& s = fd.sensors[static_cast<size_t>(i)];
    if (!s.present || !s.imu_fresh) continue;
    const auto ii = static_cast<size_t>(i);
    gsum_[ii] += s.gyr_rad_s;
    gsq_[ii] += s.gyr_rad_s.cwiseAbs2();
    asum_[ii] += s.acc_m_s2;
    asq_[ii] += s.acc_m_s2.cwiseAbs2();
  }
  ++block_n_;
  if (step_ == RoutineStep::kPinch) {
    // the finger whose tip is nearest the thumb's, if near enough (the nominal lengths are a few % off)
    const hand::HandData& hd = cal_.hand_data();
    const Vec3 thumb = hd.pose.X_P_tip[0].translation();
    int best = -1;
    double best_gap = p_.pinch_gap_m;
    for (int f = 1; f < kNumFingers; ++f) {
      if (!tracked_[static_cast<size_t>(f)]) continue;
      const double gap = (hd.pose.X_P_tip[static_cast<size_t>(f)].translation() - thumb).norm();
      if (gap < best_gap) {
        best_gap = gap;
        best = f;
      }
    }
    // sampled only while the two tips hold together (the fit takes every sample as touching): not while
    // the finger closes in, when it is near but not yet there
    const double dt = rate_hz_ > 0.0 ? 1.0 / rate_hz_ : 0.0;
    if (best < 0) {
      pinch_candidate_ = -1;
      pinch_held_s_ = 0.0;
    } else {
      const Vec3 offset = hd.pose.X_P_tip[static_cast<size_t>(best)].translation() - thumb;
      if (best != pinch_candidate_) {
        pinch_candidate_ = best;
        pinch_offset_avg_P_ = offset;
        pinch_held_s_ = 0.0;
      } else {
        pinch_offset_avg_P_ += (1.0 - std::exp(-dt / p_.pinch_still_tau_s)) * (offset - pinch_offset_avg_P_);
        pinch_held_s_ = (offset - pinch_offset_avg_P_).norm() < p_.pinch_still_m ? pinch_held_s_ + dt : 0.0;
      }
      if (pinch_held_s_ < p_.pinch_settle_s) best = -1;
    }
    if (best != pinch_finger_) {
      if (pinch_finger_ >= 0) cal_.end_pinch();
      if (best >= 0) {
        const int every = std::max(1, static_cast<int>(std::lround(p_.pinch_sample_s * std::max(rate_hz_, 1.0))));
        cal_.begin_pinch(static_cast<Finger>(best), every);
      }
      pinch_finger_ = best;
    }
    if (pinch_finger_ >= 0 && rate_hz_ > 0.0) pinch_s_[static_cast<size_t>(pinch_finger_)] += 1.0 / rate_hz_;
  }
  if (t_s_ - block_t0_s_ >= p_.block_s) end_block();
}

void CalibrationRoutine::end_block() {
  const double len = t_s_ - block_t0_s_;
  block_t0_s_ = t_s_;
  const int n = cal_.fusion_model().sensor_count;
  bool still = block_n_ >= 2, fast = false;
  std::array<Vec3, kMaxSensors> gmean{}, amean{};
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    const double k = static_cast<double>(std::max(1, block_n_));
    gmean[ii] = gsum_[ii] / k;
    amean[ii] = asum_[ii] / k;
    const Vec3 gsd = (gsq_[ii] / k - gmean[ii].cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
    const Vec3 asd = (asq_[ii] / k - amean[ii].cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
    if (gsd.maxCoeff() > p_.still_gyr_rad_s || asd.maxCoeff() > p_.still_acc_m_s2) still = false;
    if (run_s_ > 0.0 && ((gmean[ii] - run_gyr_[ii]).cwiseAbs().maxCoeff() > p_.still_gyr_rad_s ||
                         (amean[ii] - run_acc_[ii]).cwiseAbs().maxCoeff() > p_.still_acc_m_s2))
      still = false;
    // after step 1 the bias is removed: the mean rate is the motion
    if (step_ != RoutineStep::kStill && gmean[ii].norm() > p_.turn_rad_s) fast = true;
  }
  gsum_.fill(Vec3::Zero());
  gsq_.fill(Vec3::Zero());
  asum_.fill(Vec3::Zero());
  asq_.fill(Vec3::Zero());
  block_n_ = 0;
  if (still) {
    if (run_s_ == 0.0) {
      run_gyr_ = gmean;
      run_acc_ = amean;
    }
    run_s_ += len;
  } else {
    run_s_ = 0.0;
  }
  // the samples needed: the window in seconds at the measured rate (a dropped frame or two is fine)
  const auto samples = [&](double seconds) { return std::max(10, static_cast<int>(0.8 * seconds * rate_hz_)); };
  switch (step_) {
    case RoutineStep::kStill:
      if (!still) {
        cal_.begin_still();  // what the calibrator gathered moved: start again
      } else if (run_s_ >= p_.still_s) {
        fusion::GyroBiasParams gp;
        gp.min_samples = samples(p_.still_s);
        gp.max_std_rad_s = p_.still_gyr_rad_s;
        gp.max_acc_std_m_s2 = p_.still_acc_m_s2;
        try {
          cal_.end_still(gp);
        } catch (const InputError& e) {
          say(std::string("  still window refused, again: ") + e.what());
          cal_.begin_still();
          run_s_ = 0.0;
          break;
        }
        say("  gyroscope bias fitted for every sensor");
        run_s_ = 0.0;
        if (p_.turn) {
          start_step(RoutineStep::kWaitTurn);
          cal_.begin_rotate();
        } else {
          start_step(RoutineStep::kSettle);
        }
      }
      break;
    case RoutineStep::kWaitTurn:
      if (fast) {
        start_step(RoutineStep::kTurn);  // the block that moved is in the calibrator already
      } else {
        cal_.begin_rotate();  // drop the still block
      }
      break;
    case RoutineStep::kTurn:
      if (t_s_ - step_t0_s_ >= p_.turn_min_s && run_s_ >= p_.turn_end_still_s) {
        const std::vector<std::string> refused = cal_.end_rotate(p_.fit_magnetometers);
        for (const std::string& r : refused) say("  kept for " + r);
        refused_ = static_cast<int>(refused.size());
        if (refused.empty()) say("  magnetometers and gyroscope scale fitted for every sensor");
        for (int i = 0; i < n; ++i) {
          const fusion::SensorCalibration& c = cal_.fusion_model().sensors[static_cast<size_t>(i)].calibration;
          std::ostringstream os;
          os.precision(3);
          os << "  sensor " << i << ": field " << c.mag_field_uT << " uT, ellipsoid residual "
             << 100.0 * c.mag_fit_error << " %, hard iron |" << c.mag_hard_iron_uT.norm() << "| uT";
          say(os.str());
        }
        run_s_ = 0.0;
        start_step(RoutineStep::kSettle);
      }
      break;
    case RoutineStep::kSettle:
      if (still && run_s_ >= p_.settle_s) {
        cal_.begin_zero();
        run_s_ = 0.0;
        start_step(RoutineStep::kZero);
      }
      break;
    case RoutineStep::kZero:
      if (!still) {
        run_s_ = 0.0;
        start_step(RoutineStep::kSettle);  // it moved: settle and start again
      } else if (run_s_ >= p_.zero_s) {
        cal_.end_zero();
        say("  zero pose (mounts) done");
        start_step(RoutineStep::kPinch);
      }
      break;
    case RoutineStep::kPinch:
    case RoutineStep::kDone:
      break;
  }
}

bool CalibrationRoutine::done() const {
  if (step_ != RoutineStep::kPinch) return step_ == RoutineStep::kDone;
  for (int f = 1; f < kNumFingers; ++f)
    if (tracked_[static_cast<size_t>(f)] && pinch_s_[static_cast<size_t>(f)] < p_.pinch_per_finger_s) return false;
  return true;
}

hand::LinkLengthResult CalibrationRoutine::finish() {
  if (step_ != RoutineStep::kPinch && step_ != RoutineStep::kDone) {
    throw InputError(std::string("calibration routine: the data ended in step '") + routine_step_name(step_) + "' (" +
                     std::to_string(frames_) + " frames, " + std::to_string(t_s_) +
                     " s); see engine/calibrate/README.md for the poses");
  }
  if (pinch_finger_ >= 0) cal_.end_pinch();
  pinch_finger_ = -1;
  step_ = RoutineStep::kDone;
  return cal_.fit_links();
}

std::vector<std::string> CalibrationRoutine::take_messages() {
  std::vector<std::string> out;
  out.swap(messages_);
  return out;
}

}  // namespace hapticd::calibrate

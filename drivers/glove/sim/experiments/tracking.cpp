#include "drivers/glove/sim/experiments/tracking.h"

#include "drivers/driver_catalog.h"

#include <spdlog/spdlog.h>
#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <memory>
#include <random>
#include <utility>

#include "drivers/glove/replay/glove_log.h"
#include "drivers/glove/sim/motions.h"
#include "drivers/glove/sim/pinch_motion.h"
#include "drivers/glove/sim/sim_glove.h"
#include "engine/calibrate/hand_calibrator.h"
#include "engine/calibrate/routine.h"
#include "engine/core/error.h"
#include "engine/fusion/calibration.h"
#include "engine/fusion/fuse_stage.h"
#include "engine/fusion/registry.h"
#include "engine/hand/calibration.h"
#include "engine/hand/heading_constraint.h"
#include "engine/hand/joints.h"
#include "engine/hand/kinematics.h"
#include "engine/hand/tracker_fusion.h"
#include "engine/scene/scene.h"

namespace hapticd::experiments {

using calibrate::HandCalibrator;
using calibrate::make_glove_model;
namespace {

using hand::Dof;
using hand::JointAngles;
namespace sim = glove::sim;

hand::LayoutId device_counterpart(hand::LayoutId id, bool devices) {
  using L = hand::LayoutId;
  if (devices) return id == L::kPaper12 ? L::kDevices11 : id == L::kPrototype6 ? L::kPrototype5 : id;
  return id == L::kDevices11 ? L::kPaper12 : id == L::kPrototype5 ? L::kPrototype6 : id;
}

Pose palm_rest(const sim::MotionParams& p) {
  sim::MotionSample s;
  sim::make_motion("still", hand::make_hand_model({}), p)->sample(0.0, s);
  return s.X_WP;
}

double length_rmse_mm(const hand::HandModel& a, const hand::HandModel& b) {
  double sum = 0.0;
  for (size_t f = 0; f < kNumFingers; ++f) {
    for (size_t k = 0; k < 3; ++k) sum += std::pow(a.digits[f].length_m[k] - b.digits[f].length_m[k], 2);
  }
  return 1e3 * std::sqrt(sum / 15.0);
}

}  // namespace

namespace {
// Trials this long report their first and last minute's joint RMSE (a drift check).
bool reports_minutes(double trial_s) { return trial_s >= 120.0; }
}  // namespace

std::vector<std::string> tracking_experiment_names() {
  return {"exp1_fixed",   "exp1_follow",       "exp2_flexion",  "exp2_abduction",       "exp3",
          "exp3_devices", "exp3_strong_motor", "table_devices", "natural_10min_devices"};
}

std::vector<std::string> tracking_default_experiment_names() {
  std::vector<std::string> names = tracking_experiment_names();
  std::erase(names, "natural_10min_devices");
  return names;
}

std::string experiments_dir() {
  if (const char* env = std::getenv("HAPTICD_EXPERIMENTS_DIR"); env != nullptr && *env != 0) return env;
  if (std::filesystem::is_directory("scenes/experiments")) return "scenes/experiments";
  return HAPTICD_SOURCE_EXPERIMENTS_DIR;
}

namespace {

// The experiment's scene: the trial motion, whether the devices' magnets are on, the hand.
struct ExperimentScene {
  std::string name, motion;
  bool devices = false;
  // from the scene's glove options: the trial's length (motion_params.duration_s; 0: the motion's own),
  // the room's field (Earth, a uniform offset, a fixed magnetic object such as a steel table) and the
  // devices' magnet
  sim::SimGloveOptions glove;
  scene::HandSpec hand;
  hand::LayoutId layout = hand::LayoutId::kPaper12;
};

ExperimentScene load_experiment(const std::string& experiment) {
  const bool is_path = experiment.find('/') != std::string::npos || experiment.ends_with(".yaml");
  const std::string path = is_path ? experiment : experiments_dir() + "/" + experiment + ".yaml";
  if (!is_path && !std::filesystem::exists(path)) {
    std::string known;
    for (const std::string& n : tracking_experiment_names()) known += (known.empty() ? "" : ", ") + n;
    throw InputError("unknown experiment '" + experiment + "' (no " + path + "; known: " + known + ")");
  }
  const scene::SceneSpec spec = scene::load_scene(path, {.drivers = &drivers::catalog()});
  if (spec.glove.driver.kind != "sim")
    throw InputError(path + ": an experiment needs the simulated glove (glove: {driver: sim})");
  ExperimentScene e;
  e.name = spec.name;
  e.motion = spec.glove.options.string("motion", "");
  if (e.motion.empty()) throw InputError(path + ": an experiment needs glove.options.motion (the trial)");
  e.devices = spec.glove.options.string("devices", "none") != "none";
  e.glove = sim::parse_sim_glove_options(spec.glove.options.as_strings());
  e.hand = spec.hand;
  e.layout = spec.hand.sensor_layout;
  return e;
}

}  // namespace

namespace {

// The fusion model of a simulated glove: sensor-level calibration (paper §II: accelerometer bias/scale,
// magnetometer hard/soft iron) taken as ideal from the simulator's drawn errors, the magnetometer
// calibrated "in place" at the flat posture (devices mounted, as the paper prescribes); the gyroscope
// bias is left to calibration step 1.
// filter: every sensor's (compiled at the glove's rate).
// ideal_mag false: the magnetometers uncalibrated (counts × scale), for the routine to fit.
fusion::FusionModel sim_fusion_model(const sim::SimGlove& glove, const fusion::FilterModel& filter,
                                     bool ideal_mag = true) {
  const sim::SimGloveOptions& opt = glove.options();
  fusion::FusionModel fm;
  fm.sensor_count = glove.sensor_count();
  fm.ranges = opt.ranges;
  fm.nominal_dt_s = 1.0 / opt.rate_Hz;
  sim::SimTruth t0;
  glove.truth_at(1.0, t0);
  for (int i = 0; i < fm.sensor_count; ++i) {
    const auto ii = static_cast<size_t>(i);
    const sim::SensorErrors& e = glove.sensor_errors(i);
    fusion::SensorCalibration& c = fm.sensors[ii].calibration;
    c.acc_T = e.acc_T.inverse();
    c.acc_bias_m_s2 = e.acc_bias_m_s2;
    const Vec3 B_room_S = t0.q_WS[ii].conjugate() * opt.room.field_W_uT(t0.p_W_sensor[ii]);
    c.mag_S = e.mag_T.inverse();
    c.mag_hard_iron_uT = e.mag_bias_uT + e.mag_T * (t0.B_S_uT[ii] - B_room_S);
    c.mag_in_place = true;
    if (!ideal_mag) c = fusion::SensorCalibration{.acc_bias_m_s2 = c.acc_bias_m_s2, .acc_T = c.acc_T};
    fm.sensors[ii].filter = filter;
  }
  return fm;
}

// The devices' magnets as their data sheet gives them (the simulator's nominal device, not its drawn
// sensor placement), on the fingers the simulated glove carries devices on.
hand::DeviceFieldModel device_field_of(const sim::SimGlove& glove, const hand::HandModel& nominal) {
  std::array<bool, kNumFingers> on{};
  for (int f = 0; f < kNumFingers; ++f) on[static_cast<size_t>(f)] = glove.device(static_cast<Finger>(f)).present;
  const sim::SimGloveOptions& opt = glove.options();
  hand::DeviceMagnetSpec spec;
  spec.offset_from_sensor_m = opt.dipole_offset_from_sensor_m;
  spec.offset_from_distal_m = opt.dipole_offset_from_distal_m;
  spec.moment_G_Am2 = opt.dipole_axis_G.normalized() * opt.dipole_moment_Am2;
  return hand::make_device_field_model(nominal, on, spec);
}

struct SimSession {
  std::unique_ptr<sim::SimGlove> glove;
  hand::HandModel truth_model;
  std::shared_ptr<const sim::PinchMotion> pinch;
  double t_flat1 = 0, t_rotate0 = 0, t_rotate1 = 0, t_pinch0 = 0, t_pinch1 = 0, t_trial0 = 0, duration = 0;
  int gyro_scale_refused = 0;  // sensors whose scale fit was refused (identity kept)
};

// calib_flat, calib_rotate (when rotate: the gyroscope-scale step), the pinch postures, then the trial
// (if any), on the true hand of the seed. routine: the routine's poses (engine/calibrate/routine.h):
// flat, turn, flat again (4 s, the zero pose), pinches.
SimSession make_sim_session(const hand::HandModel& nominal, const sim::SimGloveOptions& opt, const char* trial_motion,
                            bool rotate, bool routine = false, double trial_duration_s = 0.0) {
  SimSession s;
  s.truth_model = sim::SimGlove(nominal, opt, sim::make_motion("still", nominal)).true_model();
  const Pose X_rest = palm_rest(opt.motion_params);
  const auto flat = sim::make_motion("calib_flat", s.truth_model, opt.motion_params);
  s.pinch = std::make_shared<const sim::PinchMotion>(s.truth_model, X_rest);
  const double tr = opt.motion_params.transition_s;
  std::vector<sim::MotionPtr> parts{flat};
  s.t_flat1 = flat->duration_s();
  double t = s.t_flat1 + tr;
  if (rotate) {
    const auto turn = sim::make_motion("calib_rotate", s.truth_model, opt.motion_params);
    parts.push_back(turn);
    s.t_rotate0 = t;
    s.t_rotate1 = t + turn->duration_s();
    t = s.t_rotate1 + tr;
  }
  if (routine) {
    sim::MotionParams still = opt.motion_params;
    still.duration_s = 4.0;
    parts.push_back(sim::make_motion("still", s.truth_model, still));
    t += 4.0 + tr;
  }
  parts.push_back(s.pinch);
  s.t_pinch0 = t;
  s.t_pinch1 = s.t_pinch0 + s.pinch->duration_s();
  s.t_trial0 = s.t_pinch1 + tr;
  sim::MotionParams trial = opt.motion_params;
  if (trial_duration_s > 0.0) trial.duration_s = trial_duration_s;
  if (trial_motion) parts.push_back(sim::make_motion(trial_motion, s.truth_model, trial));
  const auto seq = sim::make_sequence(parts, tr);
  s.duration = seq->duration_s();
  s.glove = std::make_unique<sim::SimGlove>(nominal, opt, seq);
  return s;
}

// Plays the whole session at the glove's rate: on_frame(k, t, frame, truth) for every frame, one per
// period k (t = k / rate, s), between the glove's start and stop.
template <class OnFrame>
void play_session(SimSession& s, OnFrame&& on_frame) {
  const double rate = s.glove->options().rate_Hz, dt = 1.0 / rate;
  GloveFrame frame;
  sim::SimTruth truth;
  s.glove->start();
  const auto total = static_cast<uint64_t>(std::floor(s.duration * rate));
  for (uint64_t k = 0; k <= total; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (s.glove->read_until(t, &frame, &truth, 1) == 1) on_frame(k, t, frame, truth);
  }
  s.glove->stop();
}

// Runs the session: the calibration script by time, then on_trial(truth, calibrator) for every sample
// of the trial. exact: true orientations instead of the fusion filters.
template <class OnTrial>
hand::LinkLengthResult run_sim_session(SimSession& s, HandCalibrator& cal, bool exact, bool calibrate,
                                       OnTrial&& on_trial) {
  // step 1 window and step 2 window inside calib_flat (the filters converge in between)
  const double t_bias0 = 0.3, t_bias1 = std::min(s.t_flat1 - 0.2, 1.5);
  const double t_zero0 = std::max(t_bias1 + 0.3, s.t_flat1 - 1.0), t_zero1 = s.t_flat1 - 0.05;
  enum { kBeforeBias, kBias, kBeforeZero, kZero, kBeforeRotate, kRotate, kPinches, kTrial } stage = kBeforeBias;
  size_t hold = 0;
  bool in_hold = false;
  hand::LinkLengthResult fit;
  play_session(s, [&](uint64_t, double t, const GloveFrame& frame, const sim::SimTruth& truth) {
    if (calibrate) {
      if (stage == kBeforeBias && t >= t_bias0) {
        cal.begin_still();
        stage = kBias;
      }
      if (stage == kBias && t > t_bias1) {
        cal.end_still();
        stage = kBeforeZero;
      }
      if (stage == kBeforeZero && t >= t_zero0) {
        cal.begin_zero();
        stage = kZero;
      }
      if (stage == kZero && t > t_zero1) {
        cal.end_zero();
        stage = s.t_rotate1 > 0.0 ? kBeforeRotate : kPinches;
      }
      if (stage == kBeforeRotate && t >= s.t_rotate0) {
        cal.begin_rotate();
        stage = kRotate;
      }
      if (stage == kRotate && t > s.t_rotate1) {
        for (const std::string& r : cal.end_rotate()) {  // identity kept for these sensors
          spdlog::debug("gyroscope scale kept for {}", r);
          ++s.gyro_scale_refused;
        }
        stage = kPinches;
      }
      if (stage == kPinches) {
        const auto& holds = s.pinch->holds();
        const double tp = t - s.t_pinch0;
        if (in_hold && tp > holds[hold].t1) {
          cal.end_pinch();
          in_hold = false;
          ++hold;
        }
        if (!in_hold && hold < holds.size() && tp >= holds[hold].t0) {
          cal.begin_pinch(holds[hold].finger);
          in_hold = true;
        }
        if (tp >= s.pinch->duration_s() - 0.25) {  // back at rest after the last posture
          fit = cal.fit_links();
          stage = kTrial;
        }
      }
    }
    if (exact) {
      cal.add_orientations(truth.q_WS.data());
    } else {
      cal.add(frame);
    }
    if (t >= s.t_trial0) on_trial(truth, cal);
  });
  return fit;
}

// The routine's session: every frame through the data-driven routine until the pinches end (by the
// script's clock: a recording ends there too), then on_trial for the trial's samples.
template <class OnTrial>
hand::LinkLengthResult run_routine_session(SimSession& s, HandCalibrator& cal, OnTrial&& on_trial) {
  calibrate::CalibrationRoutine routine(cal);
  hand::LinkLengthResult fit;
  bool calibrating = true;
  play_session(s, [&](uint64_t, double t, const GloveFrame& frame, const sim::SimTruth& truth) {
    if (calibrating && t >= s.t_pinch1 - 0.25) {
      fit = routine.finish();
      s.gyro_scale_refused = routine.gyro_scale_refused();
      calibrating = false;
    }
    if (calibrating) {
      routine.add(frame);
    } else {
      cal.add(frame);
    }
    for (const std::string& line : routine.take_messages()) spdlog::debug("routine: {}", line);
    if (t >= s.t_trial0) on_trial(truth, cal);
  });
  return fit;
}

// A VR tracker strapped to the back of the hand, as the bench simulates it: a pose every 1/90 s with
// 0.5 mm and 0.1° of noise (1σ per axis), reaching the server 20 ms after it was measured; fused with the
// palm sensor by engine/hand/tracker_fusion.h as the loop does (the tracker's mount given, as in a scene).
class SimulatedTracker {
 public:
  static constexpr double kRateHz = 90.0;
  static constexpr double kLatencyS = 0.020;
  static constexpr double kPositionNoiseM = 0.0005;
  static constexpr double kOrientationNoiseDeg = 0.1;

  explicit SimulatedTracker(uint64_t seed) : rng_(seed ^ 0x7a3c5e11d2b94f61ULL) {
    model_.enabled = true;
    model_.latency_s = kLatencyS;
    model_.X_TP.linear() = Quat(Eigen::AngleAxisd(0.3, Vec3(0.0, 1.0, 0.2).normalized())).toRotationMatrix();
    model_.X_TP.translation() =
        Vec3(-0.02, 0.0, -0.03);  // the palm origin seen from the tracker on the back of the hand
  }

  // One glove frame at t_s: the true palm pose (what the tracker measures), the palm sensor's orientation;
  // returns the fused palm pose (the palm sensor's orientation alone until the first pose arrives).
  Pose step(double t_s, const Pose& X_WP_true, const Quat& q_WP_imu) {
    hand::tracker_push_palm(state_, t_s, q_WP_imu);
    if (next_measure_s_ < 0.0) next_measure_s_ = t_s;
    while (t_s >= next_measure_s_) {  // measured now, arriving after the latency
      in_flight_.push_back({t_s + kLatencyS, noisy(X_WP_true) * model_.X_TP.inverse()});
      next_measure_s_ += 1.0 / kRateHz;
    }
    // delivered at their arrival instant, as a 1 kHz loop would take them (the glove may be slower)
    while (!in_flight_.empty() && in_flight_.front().first <= t_s) {
      hand::tracker_sample(model_, state_, in_flight_.front().first, in_flight_.front().second);
      in_flight_.pop_front();
    }
    Pose X = Pose::Identity();
    X.linear() = hand::tracker_fused_q_WP(state_, q_WP_imu).toRotationMatrix();
    X.translation() = state_.samples > 0 ? hand::tracker_palm_position(model_, state_, t_s) : X_WP_true.translation();
    return X;
  }

 private:
  Pose noisy(const Pose& X) {
    const Vec3 dp(n_(rng_), n_(rng_), n_(rng_));
    const Vec3 dr(n_(rng_), n_(rng_), n_(rng_));
    Pose out = X;
    out.translation() += kPositionNoiseM * dp;
    const Vec3 r = deg_to_rad(kOrientationNoiseDeg) * dr;
    out.linear() = Eigen::AngleAxisd(r.norm(), r.norm() > 0 ? Vec3(r.normalized()) : Vec3::UnitX()).toRotationMatrix() *
                   X.linear();
    return out;
  }

  hand::TrackerFusionModel model_;
  hand::TrackerFusionState state_;
  std::deque<std::pair<double, Pose>> in_flight_;  // (arrival time, X_WT)
  double next_measure_s_ = -1.0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n_{0.0, 1.0};
};

}  // namespace

hand::HandCalibration calibrate_simulated(const loop::Model& scene, uint64_t seed, hand::LinkLengthResult* fit_out) {
  const hand::HandModel& nominal = scene.hand;
  sim::SimGloveOptions opt;
  opt.seed = seed;
  opt.devices = "auto";
  SimSession s = make_sim_session(nominal, opt, nullptr, true);
  loop::Model m =
      make_glove_model(nominal, sim_fusion_model(*s.glove, scene.fusion.sensors[0].filter), s.glove->options().rate_Hz);
  m.joint_heading_tau_s = scene.joint_heading_tau_s;
  HandCalibrator cal(std::move(m));
  const hand::LinkLengthResult fit = run_sim_session(s, cal, false, true, [](const sim::SimTruth&, HandCalibrator&) {});
  if (fit_out) *fit_out = fit;
  return cal.result();
}

void write_routine_recording(const std::string& path, const hand::HandModel& nominal, uint64_t seed, double rate_hz) {
  sim::SimGloveOptions opt;
  opt.seed = seed;
  opt.rate_Hz = rate_hz;
  SimSession s = make_sim_session(nominal, opt, nullptr, true, true);
  glove::GloveLogWriter w(path, {.loop_rate_hz = rate_hz, .source = "sim (calibration routine)"});
  w.set_ranges(s.glove->sensor_ranges());
  play_session(s, [&](uint64_t k, double, const GloveFrame& frame, const sim::SimTruth&) {
    w.write({.kind = glove::GloveLogKind::kFrame, .tracking_lost = false, .tick = k, .frame = frame});
  });
  w.close();
}

TrackingResult run_tracking_experiment(const TrackingConfig& cfg) {
  const ExperimentScene exp = load_experiment(cfg.experiment);
  const bool exact = cfg.filter == "exact";
  if (!exact) (void)fusion::make_filter_model(cfg.filter, cfg.params, 1e-3);  // validates the name and parameters

  TrackingResult res;
  res.experiment = exp.name;
  res.filter = cfg.filter;
  res.devices = exp.devices;
  hand::HandParams hp;
  hp.side = cfg.side ? *cfg.side : exp.hand.side;
  hp.hand_length_m = exp.hand.hand_length_m;
  hp.hand_breadth_m = exp.hand.hand_breadth_m;
  hp.layout = device_counterpart(cfg.layout ? *cfg.layout : exp.layout, exp.devices);
  res.layout = std::string(hand::layout_name(hp.layout));
  const hand::HandModel nominal = hand::make_hand_model(hp);

  sim::SimGloveOptions opt;
  opt.seed = cfg.seed;
  opt.devices = exp.devices ? "auto" : "none";
  opt.room = exp.glove.room;
  opt.dipole_moment_Am2 = exp.glove.dipole_moment_Am2;
  opt.dipole_axis_G = exp.glove.dipole_axis_G;
  opt.dipole_offset_from_sensor_m = exp.glove.dipole_offset_from_sensor_m;
  opt.dipole_offset_from_distal_m = exp.glove.dipole_offset_from_distal_m;
  opt.length_error = cfg.length_error;
  opt.noise = cfg.noise;
  opt.imperfections = cfg.noise;
  if (cfg.glove_rate_hz > 0.0) opt.rate_Hz = cfg.glove_rate_hz;
  if (cfg.mag_hard_iron_uT) opt.mag.bias_uT = *cfg.mag_hard_iron_uT;
  if (cfg.mag_soft_iron) opt.mag.scale = opt.mag.cross_axis = *cfg.mag_soft_iron;
  if (cfg.mag_misalignment_deg) opt.mag.misalignment_deg = *cfg.mag_misalignment_deg;
  if (cfg.ranges) opt.ranges = *cfg.ranges;
  const bool routine = cfg.estimate_sensor_calibration && cfg.calibrate && !exact;
  SimSession session = make_sim_session(nominal, opt, exp.motion.c_str(), cfg.calibrate && (cfg.gyro_scale || routine),
                                        routine, exp.glove.motion_params.duration_s);
  res.sim_duration_s = session.duration;
  const double rate_hz = session.glove->options().rate_Hz;
  const fusion::FilterModel filter =
      fusion::make_filter_model(exact ? "gn-cf" : cfg.filter, exact ? fusion::ParamMap{} : cfg.params, 1.0 / rate_hz);
  const fusion::FusionModel ideal = sim_fusion_model(*session.glove, filter);
  HandCalibrator cal(make_glove_model(nominal, sim_fusion_model(*session.glove, filter, !routine), rate_hz));
  res.sensor_calibration_estimated = routine;
  res.glove_rate_hz = rate_hz;
  res.ranges = session.glove->options().ranges;
  res.device_compensation = cfg.compensate_devices && exp.devices;
  res.gyro_scale = cfg.calibrate && (cfg.gyro_scale || routine) && !exact;
  if (res.device_compensation) cal.set_device_field(device_field_of(*session.glove, nominal));
  // the exact filter feeds true orientations: there is no filter heading to correct
  res.joint_heading_tau_s = exact                     ? 0.0
                            : cfg.joint_heading_tau_s ? *cfg.joint_heading_tau_s
                                                      : hand::default_joint_heading_tau_s(hp.layout);
  cal.set_heading_constraint_tau(res.joint_heading_tau_s);
  res.seed = cfg.seed;
  res.length_rmse_mm_before = length_rmse_mm(nominal, session.truth_model);

  // metrics over tracked digits (digits whose middle joint is sensed)
  bool first = true;
  JointAngles est0{}, true0{};
  double sq_joint = 0, sq_tip = 0, sq_index = 0, sq_world = 0, sq_palm = 0, sq_world_trk = 0, sq_palm_trk = 0;
  // the trial's first and last minute (trials of at least two minutes): does the error grow?
  const double trial_s = session.duration - session.t_trial0;
  const bool minutes = reports_minutes(trial_s);
  double sq_first = 0, sq_last = 0;
  long n_first = 0, n_last = 0;
  SimulatedTracker tracker(cfg.seed);
  long n_joint = 0, n_tip = 0, n_exp = 0, n_clamped = 0;
  std::array<bool, hand::kNumJoints> tracked{};
  std::array<double, hand::kNumJoints> sq_j{};
  std::array<double, kMaxSensors> sq_sensor{};  // orientation error per sensor (debug output)
  int max_dev_joint = -1;                       // where and when the largest deviation was (debug output)
  double max_dev_t = 0.0;
  for (int f = 0; f < kNumFingers; ++f) {
    const bool t =
        nominal.joint_sensed[static_cast<size_t>(hand::joint_index(static_cast<Finger>(f), Dof::kMiddleFlexion))];
    for (int d = 0; d < 4; ++d) tracked[static_cast<size_t>(f * 4 + d)] = t;
  }
  auto on_trial = [&](const sim::SimTruth& truth, HandCalibrator& c) {
    const hand::HandData& hd = c.hand_data();
    if (first) {
      est0 = hd.q;
      true0 = truth.q;
      first = false;
    }
    ++n_exp;
    if (hd.diag.clamped_mask) ++n_clamped;
    res.max_twist_deg = std::max(res.max_twist_deg, rad_to_deg(hd.diag.max_twist_rad));
    for (size_t j = 0; j < hand::kNumJoints; ++j) {
      if (!tracked[j]) continue;
      const double e = hd.q.rad[j] - truth.q.rad[j];
      sq_joint += e * e;
      if (minutes && truth.t_s - session.t_trial0 < 60.0) {
        sq_first += e * e;
        ++n_first;
      } else if (minutes && truth.t_s - session.t_trial0 >= trial_s - 60.0) {
        sq_last += e * e;
        ++n_last;
      }
      sq_j[j] += e * e;
      ++n_joint;
      const double dev = std::abs((hd.q.rad[j] - est0.rad[j]) - (truth.q.rad[j] - true0.rad[j]));
      if (rad_to_deg(dev) > res.joint_max_dev_deg) {
        res.joint_max_dev_deg = rad_to_deg(dev);
        max_dev_joint = static_cast<int>(j);
        max_dev_t = truth.t_s;
      }
    }
    // the palm position is the scene's wrist anchor (here: the true one); fingertips compared in P and W
    const Pose X_PW_true = truth.X_WP.inverse();
    const Pose X_WP_est = Pose(Eigen::Translation3d(truth.X_WP.translation()) * hd.q_WP);
    const Pose X_WP_trk = tracker.step(truth.t_s, truth.X_WP, hd.q_WP);  // with a VR tracker on the hand
    for (size_t f = 0; f < kNumFingers; ++f) {
      if (!tracked[f * 4 + 2]) continue;
      const Vec3 p_P_est = hd.pose.X_P_tip[f].translation();
      const double e2 = (p_P_est - X_PW_true * truth.p_W_tip[f]).squaredNorm();
      sq_tip += e2;
      ++n_tip;
      if (f == 1) sq_index += e2;
      sq_world += (X_WP_est * p_P_est - truth.p_W_tip[f]).squaredNorm();
      sq_world_trk += (X_WP_trk * p_P_est - truth.p_W_tip[f]).squaredNorm();
    }
    for (int i = 0; i < c.fusion_model().sensor_count; ++i) {
      const auto ii = static_cast<size_t>(i);
      sq_sensor[ii] += std::pow(quat_angle_between(c.q_WS()[ii], truth.q_WS[ii]), 2);
    }
    const double pe = quat_angle_between(hd.q_WP, Quat(truth.X_WP.linear()));
    sq_palm += pe * pe;
    const double pt = quat_angle_between(Quat(X_WP_trk.linear()), Quat(truth.X_WP.linear()));
    sq_palm_trk += pt * pt;
  };
  const hand::LinkLengthResult fit = routine ? run_routine_session(session, cal, on_trial)
                                             : run_sim_session(session, cal, exact, cfg.calibrate, on_trial);
  if (routine) {
    for (int i = 0; i < cal.fusion_model().sensor_count; ++i) {
      const auto ii = static_cast<size_t>(i);
      const fusion::SensorCalibration& fit_c = cal.fusion_model().sensors[ii].calibration;
      const fusion::SensorCalibration& true_c = ideal.sensors[ii].calibration;
      res.mag_hard_iron_error_uT =
          std::max(res.mag_hard_iron_error_uT, (fit_c.mag_hard_iron_uT - true_c.mag_hard_iron_uT).norm());
      // the fitted map against the ideal one, up to the field's scale: its rotation is the alignment error
      const Mat3 E = fit_c.mag_S * true_c.mag_S.inverse();
      const Eigen::JacobiSVD<Mat3> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
      const Mat3 R = svd.matrixU() * svd.matrixV().transpose();
      res.mag_alignment_error_deg = std::max(res.mag_alignment_error_deg, rad_to_deg(Eigen::AngleAxisd(R).angle()));
    }
  }
  res.link_fit_ok = fit.ok;
  res.link_condition = fit.condition_number;
  res.pinch_samples = fit.samples;
  res.link_gap_before_mm = 1e3 * fit.residual_rms_before_m;
  res.link_gap_after_mm = 1e3 * fit.residual_rms_after_m;
  // --log-level debug: where the error is (per joint, per sensor, the largest deviation)
  if (spdlog::should_log(spdlog::level::debug)) {
    const auto rms_deg = [&](double sq) {
      return rad_to_deg(std::sqrt(sq / static_cast<double>(std::max(1L, n_exp))));
    };
    for (size_t j = 0; j < hand::kNumJoints; ++j) {
      if (tracked[j]) spdlog::debug("{:<28} rmse {:7.3f} deg", hand::joint_name(static_cast<int>(j)), rms_deg(sq_j[j]));
    }
    for (int i = 0; i < cal.fusion_model().sensor_count; ++i) {
      spdlog::debug("sensor {:2} orientation rmse {:7.3f} deg", i, rms_deg(sq_sensor[static_cast<size_t>(i)]));
    }
    spdlog::debug("largest deviation: {} at t = {:.3f} s (trial from {:.3f} s)", hand::joint_name(max_dev_joint),
                  max_dev_t, session.t_trial0);
    if (!fit.ok) spdlog::debug("link fit: {}", fit.reason);
  }
  res.samples = static_cast<int>(n_exp);
  res.joint_rmse_deg = rad_to_deg(std::sqrt(sq_joint / std::max(1L, n_joint)));
  res.trial_s = trial_s;
  if (minutes) {
    res.joint_rmse_first_min_deg = rad_to_deg(std::sqrt(sq_first / static_cast<double>(std::max(1L, n_first))));
    res.joint_rmse_last_min_deg = rad_to_deg(std::sqrt(sq_last / static_cast<double>(std::max(1L, n_last))));
  }
  res.tip_rmse_mm = 1e3 * std::sqrt(sq_tip / std::max(1L, n_tip));
  res.index_tip_rmse_mm = 1e3 * std::sqrt(sq_index / std::max(1L, n_exp));
  res.tip_world_rmse_mm = 1e3 * std::sqrt(sq_world / std::max(1L, n_tip));
  res.palm_rmse_deg = rad_to_deg(std::sqrt(sq_palm / std::max(1L, n_exp)));
  res.tip_world_tracker_rmse_mm = 1e3 * std::sqrt(sq_world_trk / std::max(1L, n_tip));
  res.palm_tracker_rmse_deg = rad_to_deg(std::sqrt(sq_palm_trk / std::max(1L, n_exp)));
  res.clamped_fraction = static_cast<double>(n_clamped) / static_cast<double>(std::max(1L, n_exp));
  res.length_rmse_mm_after = length_rmse_mm(cal.model(), session.truth_model);
  res.gyro_scale_refused = session.gyro_scale_refused;
  res.palm_heading_fix_deg = rad_to_deg(cal.palm_heading_rad());
  for (int i = 0; i < cal.fusion_model().sensor_count; ++i) {
    const Mat3& T_true = session.glove->sensor_errors(i).gyr_T;
    const Mat3& T_fit = cal.fusion_model().sensors[static_cast<size_t>(i)].calibration.gyr_T;
    res.gyro_T_error_before = std::max(res.gyro_T_error_before, (T_true - Mat3::Identity()).cwiseAbs().maxCoeff());
    res.gyro_T_error_after =
        std::max(res.gyro_T_error_after, (T_fit * T_true - Mat3::Identity()).cwiseAbs().maxCoeff());
  }
  return res;
}

namespace {
double round3(double v) { return std::round(v * 1000.0) / 1000.0; }
// What was run: the same keys, in the same order, in per-seed and summary lines.
void put_setup(nlohmann::ordered_json& j, const TrackingResult& r) {
  j["experiment"] = r.experiment;
  j["layout"] = r.layout;
  j["filter"] = r.filter;
  j["devices"] = r.devices;
  j["device_compensation"] = r.device_compensation;
  j["gyro_scale"] = r.gyro_scale;
  j["joint_heading_tau_s"] = r.joint_heading_tau_s;
  j["sensor_calibration"] = r.sensor_calibration_estimated ? "estimated" : "ideal";
  j["glove_rate_hz"] = r.glove_rate_hz;
  j["acc_range_g"] = 16384.0 / acc_counts_per_g(r.ranges.acc) * 2.0;
  j["gyro_range_dps"] = 131.0 / gyro_counts_per_dps(r.ranges.gyro) * 250.0;
}
}  // namespace

std::string to_json_line(const TrackingResult& r) {
  nlohmann::ordered_json j;
  put_setup(j, r);
  j["seed"] = r.seed;
  j["joint_rmse_deg"] = round3(r.joint_rmse_deg);
  j["joint_max_dev_deg"] = round3(r.joint_max_dev_deg);
  if (reports_minutes(r.trial_s))
    j["joint_rmse_minute_deg"] = {{"first", round3(r.joint_rmse_first_min_deg)},
                                  {"last", round3(r.joint_rmse_last_min_deg)}};
  j["tip_rmse_mm"] = round3(r.tip_rmse_mm);
  j["index_tip_rmse_mm"] = round3(r.index_tip_rmse_mm);
  j["tip_world_rmse_mm"] = round3(r.tip_world_rmse_mm);
  j["palm_rmse_deg"] = round3(r.palm_rmse_deg);
  j["tip_world_tracker_rmse_mm"] = round3(r.tip_world_tracker_rmse_mm);
  j["palm_tracker_rmse_deg"] = round3(r.palm_tracker_rmse_deg);
  j["length_rmse_mm"] = {{"before", round3(r.length_rmse_mm_before)}, {"after", round3(r.length_rmse_mm_after)}};
  j["link_fit"] = {{"ok", r.link_fit_ok},
                   {"condition", round3(r.link_condition)},
                   {"samples", r.pinch_samples},
                   {"gap_before_mm", round3(r.link_gap_before_mm)},
                   {"gap_after_mm", round3(r.link_gap_after_mm)}};
  j["gyro_T_error_pct"] = {{"before", round3(100.0 * r.gyro_T_error_before)},
                           {"after", round3(100.0 * r.gyro_T_error_after)},
                           {"refused_sensors", r.gyro_scale_refused}};
  j["palm_heading_fix_deg"] = round3(r.palm_heading_fix_deg);
  if (r.sensor_calibration_estimated)
    j["mag_fit"] = {{"hard_iron_error_uT", round3(r.mag_hard_iron_error_uT)},
                    {"alignment_error_deg", round3(r.mag_alignment_error_deg)}};
  j["clamped_fraction"] = round3(r.clamped_fraction);
  j["max_twist_deg"] = round3(r.max_twist_deg);
  j["samples"] = r.samples;
  return j.dump();
}

std::string summary_json_line(const std::vector<TrackingResult>& runs) {
  nlohmann::ordered_json j;
  if (runs.empty()) return "{}";
  auto mean = [&](double TrackingResult::*field) {
    double s = 0.0;
    for (const auto& r : runs) s += r.*field;
    return round3(s / static_cast<double>(runs.size()));
  };
  double worst = 0.0;
  for (const auto& r : runs) worst = std::max(worst, r.joint_max_dev_deg);
  const TrackingResult& r0 = runs.front();
  j["summary"] = "mean over seeds";
  put_setup(j, r0);
  j["seeds"] = runs.size();
  j["joint_rmse_deg"] = mean(&TrackingResult::joint_rmse_deg);
  j["joint_max_dev_deg"] = mean(&TrackingResult::joint_max_dev_deg);
  j["joint_max_dev_deg_worst"] = round3(worst);
  if (reports_minutes(r0.trial_s))
    j["joint_rmse_minute_deg"] = {{"first", mean(&TrackingResult::joint_rmse_first_min_deg)},
                                  {"last", mean(&TrackingResult::joint_rmse_last_min_deg)}};
  j["tip_rmse_mm"] = mean(&TrackingResult::tip_rmse_mm);
  j["index_tip_rmse_mm"] = mean(&TrackingResult::index_tip_rmse_mm);
  j["palm_rmse_deg"] = mean(&TrackingResult::palm_rmse_deg);
  j["tip_world_rmse_mm"] = mean(&TrackingResult::tip_world_rmse_mm);
  j["tip_world_tracker_rmse_mm"] = mean(&TrackingResult::tip_world_tracker_rmse_mm);
  j["palm_tracker_rmse_deg"] = mean(&TrackingResult::palm_tracker_rmse_deg);
  return j.dump();
}

}  // namespace hapticd::experiments

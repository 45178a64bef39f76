#include "engine/app/bench_tracking.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <memory>

#include "drivers/glove/sim/motions.h"
#include "drivers/glove/sim/sim_glove.h"
#include "engine/core/error.h"
#include "engine/fusion/calibration.h"
#include "engine/fusion/factory.h"
#include "engine/fusion/fuse_stage.h"
#include "engine/hand/calibration.h"
#include "engine/hand/joints.h"
#include "engine/hand/kinematics.h"

namespace hapticd::app {
namespace {

using hand::Dof;
using hand::JointAngles;
namespace sim = glove::sim;

struct ExperimentDef {
  const char* name;
  const char* motion;
  bool devices;
};
constexpr ExperimentDef kExperiments[] = {
    {"exp1_fixed", "eight_fixed", false},      {"exp1_follow", "eight_follow", false},
    {"exp2_flexion", "index_flexion", false},  {"exp2_abduction", "index_abduction", false},
    {"exp3", "grasp_rotation", false},         {"exp3_devices", "grasp_rotation", true},
};

hand::LayoutId device_counterpart(hand::LayoutId id, bool devices) {
  using L = hand::LayoutId;
  if (devices) return id == L::kPaper12 ? L::kDevices11 : id == L::kPrototype6 ? L::kPrototype5 : id;
  return id == L::kDevices11 ? L::kPaper12 : id == L::kPrototype5 ? L::kPrototype6 : id;
}

// The pinch step of calibration: the thumb meets each finger in several postures (the paper: "moving
// the fingers" while pinching), each held. Postures are solved on the true hand.
class PinchMotion final : public sim::Motion {
 public:
  struct Hold {
    double t0, t1;
    Finger finger;
  };
  PinchMotion(const hand::HandModel& truth, const Pose& X_WP) : X_WP_(X_WP) {
    // candidate finger postures, in an order that varies MCP, PIP and abduction; the first five the
    // thumb reaches (within Table I) are used
    const double mcp[] = {0.5, 1.1, 0.8, 1.3, 0.65, 0.95, 1.2, 0.55};
    const double pip[] = {0.7, 1.3, 1.0, 0.6, 1.5, 0.9, 1.1, 1.4};
    const double abd[] = {-0.08, 0.08, 0.0, -0.12, 0.1, -0.04, 0.04, 0.0};
    double t = 0.5;
    JointAngles prev{};
    for (int f = 1; f < kNumFingers; ++f) {
      const auto F = static_cast<Finger>(f);
      int kept = 0;
      for (int a = 0; a < 8 && kept < 5; ++a) {
        for (int b = 0; b < 8 && kept < 5; b += 3) {
          JointAngles q{};
          q(F, Dof::kBaseFlexion) = mcp[a];
          q(F, Dof::kBaseAbduction) = abd[(a + b) % 8];
          q(F, Dof::kMiddleFlexion) = pip[(a + b) % 8];
          hand::apply_couplings(truth, q);
          if (hand::solve_thumb_pinch(truth, F, q) > 2e-5) continue;  // the thumb cannot reach it
          keys_.push_back({t, prev, q});
          t += kMove_s;
          holds_.push_back({t + 0.6, t + kHold_s - 0.05, F});  // after the filters settle
          t += kHold_s;
          prev = q;
          ++kept;
        }
      }
    }
    keys_.push_back({t, prev, JointAngles{}});
    duration_ = t + kMove_s + 0.5;
  }
  double duration_s() const noexcept override { return duration_; }
  void sample(double t, sim::MotionSample& out) const noexcept override {
    out.X_WP = X_WP_;
    out.q = JointAngles{};
    for (const Key& k : keys_) {
      if (t < k.t0) break;
      const double w = sim::smootherstep7(std::clamp((t - k.t0) / kMove_s, 0.0, 1.0));
      for (size_t j = 0; j < hand::kNumJoints; ++j) out.q.rad[j] = (1 - w) * k.from.rad[j] + w * k.to.rad[j];
    }
  }
  const std::vector<Hold>& holds() const { return holds_; }

 private:
  static constexpr double kMove_s = 0.6, kHold_s = 1.5;
  struct Key {
    double t0;
    JointAngles from, to;
  };
  Pose X_WP_;
  std::vector<Key> keys_;
  std::vector<Hold> holds_;
  double duration_ = 0.0;
};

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

std::vector<std::string> tracking_experiment_names() {
  std::vector<std::string> out;
  for (const auto& e : kExperiments) out.emplace_back(e.name);
  return out;
}

TrackingResult run_tracking_experiment(const TrackingConfig& cfg) {
  const ExperimentDef* exp = nullptr;
  for (const auto& e : kExperiments) {
    if (cfg.experiment == e.name) exp = &e;
  }
  if (!exp) throw InputError("unknown experiment '" + cfg.experiment + "'");
  const bool exact = cfg.filter == "exact";
  if (!exact) (void)fusion::make_filter(cfg.filter, {}, 1e-3);  // validates the name

  TrackingResult res;
  res.experiment = exp->name;
  res.filter = cfg.filter;
  res.devices = exp->devices;
  hand::HandParams hp;
  hp.side = cfg.side;
  hp.layout = device_counterpart(cfg.layout, exp->devices);
  res.layout = std::string(hand::layout_name(hp.layout));
  const hand::HandModel nominal = hand::make_hand_model(hp);
  const int n = nominal.layout.count;

  sim::SimGloveOptions opt;
  opt.seed = cfg.seed;
  opt.devices = exp->devices ? "auto" : "none";
  opt.length_error = cfg.length_error;
  opt.noise = cfg.noise;
  opt.imperfections = cfg.noise;
  const double rate = opt.rate_Hz, dt = 1.0 / rate;

  // the true hand (deterministic for the seed), then the motions solved on it
  const hand::HandModel truth_model = sim::SimGlove(nominal, opt, sim::make_motion("still", nominal)).true_model();
  const Pose X_rest = palm_rest(opt.motion_params);
  const auto flat = sim::make_motion("calib_flat", truth_model, opt.motion_params);
  const auto pinch = std::make_shared<const PinchMotion>(truth_model, X_rest);
  const auto trial = sim::make_motion(exp->motion, truth_model, opt.motion_params);
  const double tr = opt.motion_params.transition_s;
  const double t_pinch0 = flat->duration_s() + tr;
  const double t_exp0 = t_pinch0 + pinch->duration_s() + tr;
  const auto seq = sim::make_sequence({flat, pinch, trial}, tr);
  res.sim_duration_s = seq->duration_s();

  sim::SimGlove glove(nominal, opt, seq);
  glove.start();

  // sensor-level calibration (paper §II) taken as ideal from the simulator's drawn errors, the
  // magnetometer "in place" at the flat posture (devices mounted); the gyro bias comes from step 1
  fusion::FusionModel fm;
  fm.sensor_count = n;
  fm.ranges = opt.ranges;
  fm.nominal_dt_s = dt;
  sim::SimTruth t0;
  glove.truth_at(1.0, t0);
  for (int i = 0; i < n; ++i) {
    const sim::SensorErrors& e = glove.sensor_errors(i);
    fusion::SensorCalibration& c = fm.sensors[static_cast<size_t>(i)].calibration;
    c.acc_T = e.acc_T.inverse();
    c.acc_bias_m_s2 = e.acc_bias_m_s2;
    const Vec3 B_room_S = t0.q_WS[static_cast<size_t>(i)].conjugate() * opt.room.field_W_uT(t0.p_W_sensor[static_cast<size_t>(i)]);
    const Vec3 B_devices_S = t0.B_S_uT[static_cast<size_t>(i)] - B_room_S;
    c.mag_S = e.mag_T.inverse();
    c.mag_hard_iron_uT = e.mag_bias_uT + e.mag_T * B_devices_S;
    c.mag_in_place = true;
    fm.sensors[static_cast<size_t>(i)].filter = exact ? "gn-cf" : cfg.filter;
  }
  fusion::FusionData fd;
  if (!exact) fusion::make_fusion_data(fm, fd);

  hand::HandModel est = nominal;
  res.length_rmse_mm_before = length_rmse_mm(est, truth_model);
  hand::HandData hd;
  GloveFrame frame;
  sim::SimTruth truth;

  // step 1 window (flat and still) and step 2 window (zero pose) inside calib_flat
  const double t_bias0 = 0.3, t_bias1 = std::min(flat->duration_s() - 0.2, 1.5);
  const double t_zero0 = std::max(t_bias1 + 0.3, flat->duration_s() - 1.0), t_zero1 = flat->duration_s() - 0.05;
  std::vector<std::vector<Vec3>> gyr(static_cast<size_t>(n)), acc(static_cast<size_t>(n));
  std::vector<std::vector<Quat>> zero(static_cast<size_t>(n));
  bool bias_done = false, zero_done = false, links_done = false;
  std::vector<hand::PinchSample> pinches;
  size_t hold = 0;

  // metrics
  bool first = true;
  JointAngles est0{}, true0{};
  double sq_joint = 0, sq_tip = 0, sq_index = 0, sq_world = 0, sq_palm = 0;
  long n_joint = 0, n_tip = 0, n_exp = 0, n_clamped = 0;
  std::array<bool, hand::kNumJoints> tracked{};
  std::array<double, hand::kNumJoints> sq_j{};
  for (int f = 0; f < kNumFingers; ++f) {
    const bool t = nominal.joint_sensed[static_cast<size_t>(hand::joint_index(static_cast<Finger>(f), Dof::kMiddleFlexion))];
    for (int d = 0; d < 4; ++d) tracked[static_cast<size_t>(f * 4 + d)] = t;
  }

  const auto total = static_cast<uint64_t>(std::floor(seq->duration_s() * rate));
  for (uint64_t k = 0; k <= total; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (glove.read_until(t, &frame, &truth, 1) != 1) continue;
    std::array<Quat, kMaxSensors> q_WS{};
    if (exact) {
      q_WS = truth.q_WS;
    } else {
      fusion::calibrate_step(fm, fd, frame);
      if (!bias_done && t >= t_bias0 && t <= t_bias1) {
        for (int i = 0; i < n; ++i) {
          gyr[static_cast<size_t>(i)].push_back(fd.sensors[static_cast<size_t>(i)].gyr_rad_s);
          acc[static_cast<size_t>(i)].push_back(fd.sensors[static_cast<size_t>(i)].acc_m_s2);
        }
      }
      if (cfg.calibrate && !bias_done && t > t_bias1) {
        // step 1: gyro bias per sensor; restart the filters with it
        for (int i = 0; i < n; ++i) {
          fm.sensors[static_cast<size_t>(i)].calibration.gyr_bias_rad_s =
              fusion::fit_gyro_bias(gyr[static_cast<size_t>(i)], acc[static_cast<size_t>(i)]);
        }
        fusion::make_fusion_data(fm, fd);
        bias_done = true;
        fusion::calibrate_step(fm, fd, frame);
      }
      fusion::fuse_step(fm, fd, dt);
      for (int i = 0; i < n; ++i) q_WS[static_cast<size_t>(i)] = fd.sensors[static_cast<size_t>(i)].q_WS;
    }
    // step 2: zero pose
    if (cfg.calibrate && !zero_done) {
      if (t >= t_zero0 && t <= t_zero1) {
        for (int i = 0; i < n; ++i) zero[static_cast<size_t>(i)].push_back(q_WS[static_cast<size_t>(i)]);
      } else if (t > t_zero1) {
        std::array<Quat, kMaxSensors> mean{};
        for (int i = 0; i < n; ++i) mean[static_cast<size_t>(i)] = hand::average_quaternions(zero[static_cast<size_t>(i)]);
        hand::calibrate_zero_pose(est, mean.data());
        zero_done = true;
      }
    }
    hd.p_W_wrist = truth.X_WP.translation();
    hand::hand_step(est, hd, q_WS.data());

    // step 3: pinch samples during the holds, every 20 ms; fit when the pinch phase is over
    if (cfg.calibrate && !links_done) {
      const double tp = t - t_pinch0;
      while (hold < pinch->holds().size() && tp > pinch->holds()[hold].t1) ++hold;
      if (hold < pinch->holds().size() && tp >= pinch->holds()[hold].t0 && k % 20 == 0) {
        pinches.push_back({pinch->holds()[hold].finger, hd.q});
      }
      if (t > t_exp0 - tr) {
        const hand::LinkLengthResult fit = hand::calibrate_link_lengths(est, pinches);
        res.link_fit_ok = fit.ok;
        res.link_condition = fit.condition_number;
        res.pinch_samples = fit.samples;
        res.link_gap_before_mm = 1e3 * fit.residual_rms_before_m;
        res.link_gap_after_mm = 1e3 * fit.residual_rms_after_m;
        hand::apply_link_lengths(est, fit);
        links_done = true;
      }
    }
    if (t < t_exp0) continue;

    // the experiment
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
      sq_j[j] += e * e;
      ++n_joint;
      const double dev = std::abs((hd.q.rad[j] - est0.rad[j]) - (truth.q.rad[j] - true0.rad[j]));
      res.joint_max_dev_deg = std::max(res.joint_max_dev_deg, rad_to_deg(dev));
    }
    const Pose X_PW_true = truth.X_WP.inverse();
    for (size_t f = 0; f < kNumFingers; ++f) {
      if (!tracked[f * 4 + 2]) continue;
      const Vec3 p_P_true = X_PW_true * truth.p_W_tip[f];
      const double e2 = (hd.pose.X_P_tip[f].translation() - p_P_true).squaredNorm();
      sq_tip += e2;
      ++n_tip;
      if (f == 1) sq_index += e2;
      sq_world += (hd.pose.p_W_tip[f] - truth.p_W_tip[f]).squaredNorm();
    }
    const double pe = quat_angle_between(hd.q_WP, Quat(truth.X_WP.linear()));
    sq_palm += pe * pe;
  }
  glove.stop();
  if (std::getenv("HAPTICD_BENCH_DEBUG")) {
    for (size_t j = 0; j < hand::kNumJoints; ++j) {
      if (tracked[j]) std::fprintf(stderr, "%-28s rmse %7.3f deg\n", std::string(hand::joint_name(static_cast<int>(j))).c_str(), rad_to_deg(std::sqrt(sq_j[j] / std::max(1L, n_exp))));
    }
  }
  res.samples = static_cast<int>(n_exp);
  res.joint_rmse_deg = rad_to_deg(std::sqrt(sq_joint / std::max(1L, n_joint)));
  res.tip_rmse_mm = 1e3 * std::sqrt(sq_tip / std::max(1L, n_tip));
  res.index_tip_rmse_mm = 1e3 * std::sqrt(sq_index / std::max(1L, n_exp));
  res.tip_world_rmse_mm = 1e3 * std::sqrt(sq_world / std::max(1L, n_tip));
  res.palm_rmse_deg = rad_to_deg(std::sqrt(sq_palm / std::max(1L, n_exp)));
  res.clamped_fraction = static_cast<double>(n_clamped) / static_cast<double>(std::max(1L, n_exp));
  res.length_rmse_mm_after = length_rmse_mm(est, truth_model);
  return res;
}

std::string to_json_line(const TrackingResult& r) {
  auto round3 = [](double v) { return std::round(v * 1000.0) / 1000.0; };
  nlohmann::ordered_json j;
  j["experiment"] = r.experiment;
  j["layout"] = r.layout;
  j["filter"] = r.filter;
  j["devices"] = r.devices;
  j["joint_rmse_deg"] = round3(r.joint_rmse_deg);
  j["joint_max_dev_deg"] = round3(r.joint_max_dev_deg);
  j["tip_rmse_mm"] = round3(r.tip_rmse_mm);
  j["index_tip_rmse_mm"] = round3(r.index_tip_rmse_mm);
  j["tip_world_rmse_mm"] = round3(r.tip_world_rmse_mm);
  j["palm_rmse_deg"] = round3(r.palm_rmse_deg);
  j["length_rmse_mm"] = {{"before", round3(r.length_rmse_mm_before)}, {"after", round3(r.length_rmse_mm_after)}};
  j["link_fit"] = {{"ok", r.link_fit_ok}, {"condition", round3(r.link_condition)}, {"samples", r.pinch_samples},
                    {"gap_before_mm", round3(r.link_gap_before_mm)}, {"gap_after_mm", round3(r.link_gap_after_mm)}};
  j["clamped_fraction"] = round3(r.clamped_fraction);
  j["max_twist_deg"] = round3(r.max_twist_deg);
  j["samples"] = r.samples;
  return j.dump();
}

}  // namespace hapticd::app

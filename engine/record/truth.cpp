#include "engine/record/truth.h"

#include <cmath>
#include <limits>

#include "engine/core/error.h"
#include "engine/core/math.h"
#include "engine/hand/hand_model.h"

namespace hapticd::record {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Column of a log by name, or nullptr; values of row r at (*c)[r].
struct Col {
  const Log* log = nullptr;
  int index = -1;
  double at(std::size_t row) const {
    return log->values[row * log->header.columns.size() + static_cast<std::size_t>(index)];
  }
  explicit operator bool() const { return index >= 0; }
};

Col col(const Log& log, const std::string& name) { return {&log, log.column_index(name)}; }

double rms_of(const std::vector<double>& v) {
  double sq = 0.0;
  std::size_t n = 0;
  for (double x : v)
    if (std::isfinite(x)) {
      sq += x * x;
      ++n;
    }
  return n == 0 ? kNaN : std::sqrt(sq / static_cast<double>(n));
}

}  // namespace

TruthErrors truth_errors(const Log& ticks, const Log& truth, const std::array<bool, kNumFingers>& tracked) {
  const Col tick_e = col(ticks, "tick"), tick_t = col(truth, "tick");
  if (!tick_e || !tick_t) throw InputError("truth errors: ticks.bin and truth.bin need a 'tick' column");
  const Col t_e = col(ticks, "t_s"), valid = col(ticks, "hand_valid");

  // rows paired by tick (both logs are in tick order; a real-time run may have dropped rows in either)
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0, k = 0; i < ticks.rows && k < truth.rows;) {
    const double a = tick_e.at(i), b = tick_t.at(k);
    if (a == b) {
      pairs.emplace_back(i, k);
      ++i;
      ++k;
    } else if (a < b) {
      ++i;
    } else {
      ++k;
    }
  }
  TruthErrors e;
  e.tracked = tracked;
  for (const auto& [i, k] : pairs) e.t_s.push_back(t_e ? t_e.at(i) : tick_e.at(i));
  const auto usable = [&](std::size_t i) { return !valid || valid.at(i) != 0.0; };

  // joints: per digit and over the tracked digits
  std::array<std::array<Col, 4>, kNumFingers> je{}, jt{};
  std::array<bool, kNumFingers> has_joints{};
  for (int f = 0; f < kNumFingers; ++f) {
    has_joints[static_cast<std::size_t>(f)] = true;
    for (int d = 0; d < hand::kDofsPerDigit; ++d) {
      const std::string n(hand::joint_name(f * hand::kDofsPerDigit + d));
      je[static_cast<std::size_t>(f)][static_cast<std::size_t>(d)] = col(ticks, n);
      jt[static_cast<std::size_t>(f)][static_cast<std::size_t>(d)] = col(truth, n);
      has_joints[static_cast<std::size_t>(f)] = has_joints[static_cast<std::size_t>(f)] &&
                                                je[static_cast<std::size_t>(f)][static_cast<std::size_t>(d)] &&
                                                jt[static_cast<std::size_t>(f)][static_cast<std::size_t>(d)];
    }
  }
  bool any_joints = false;
  for (int f = 0; f < kNumFingers; ++f) any_joints = any_joints || has_joints[static_cast<std::size_t>(f)];
  for (const auto& [i, k] : pairs) {
    double sq_all = 0.0;
    int n_all = 0;
    for (int f = 0; f < kNumFingers; ++f) {
      const auto fi = static_cast<std::size_t>(f);
      if (!has_joints[fi]) continue;
      double sq = 0.0;
      for (std::size_t d = 0; d < 4; ++d) {
        const double err = rad_to_deg(je[fi][d].at(i) - jt[fi][d].at(k));
        sq += err * err;
      }
      const double rms = usable(i) ? std::sqrt(sq / 4.0) : kNaN;  // NaN truth stays NaN
      e.joint_rms_deg[fi].push_back(rms);
      if (tracked[fi]) {
        sq_all += sq;
        n_all += 4;
      }
    }
    if (any_joints) e.joint_rms_all_deg.push_back(usable(i) && n_all > 0 ? std::sqrt(sq_all / n_all) : kNaN);
  }

  // fingertips in the palm frame
  for (int f = 0; f < kNumFingers; ++f) {
    const auto fi = static_cast<std::size_t>(f);
    const std::string p = "p_P_tip_" + std::string(kFingerNames[fi]) + "_";
    std::array<Col, 3> ce{}, ct{};
    bool ok = true;
    for (int a = 0; a < 3; ++a) {
      const std::string n = p + "xyz"[a] + "_m";
      ce[static_cast<std::size_t>(a)] = col(ticks, n);
      ct[static_cast<std::size_t>(a)] = col(truth, n);
      ok = ok && ce[static_cast<std::size_t>(a)] && ct[static_cast<std::size_t>(a)];
    }
    if (!ok) continue;
    for (const auto& [i, k] : pairs) {
      const Vec3 d(ce[0].at(i) - ct[0].at(k), ce[1].at(i) - ct[1].at(k), ce[2].at(i) - ct[2].at(k));
      e.tip_error_mm[fi].push_back(usable(i) ? 1e3 * d.norm() : kNaN);
    }
  }

  // sensor orientations
  for (int s = 0;; ++s) {
    const std::string p = "q_WS_s" + std::to_string(s) + "_";
    std::array<Col, 4> ce{}, ct{};
    bool ok = true;
    for (int c = 0; c < 4; ++c) {
      const std::string n = p + "wxyz"[c];
      ce[static_cast<std::size_t>(c)] = col(ticks, n);
      ct[static_cast<std::size_t>(c)] = col(truth, n);
      ok = ok && ce[static_cast<std::size_t>(c)] && ct[static_cast<std::size_t>(c)];
    }
    if (!ok) break;
    std::vector<double> err;
    for (const auto& [i, k] : pairs) {
      const Quat qe(ce[0].at(i), ce[1].at(i), ce[2].at(i), ce[3].at(i));
      const Quat qt(ct[0].at(k), ct[1].at(k), ct[2].at(k), ct[3].at(k));
      const bool finite = qe.coeffs().allFinite() && qt.coeffs().allFinite();
      err.push_back(finite ? rad_to_deg(quat_angle_between(qe, qt)) : kNaN);
    }
    e.sensor_error_deg.push_back(std::move(err));
  }

  for (std::size_t f = 0; f < kNumFingers; ++f) {
    e.joint_rms_run_deg[f] = rms_of(e.joint_rms_deg[f]);
    e.tip_rms_run_mm[f] = rms_of(e.tip_error_mm[f]);
  }
  e.joint_rms_all_run_deg = rms_of(e.joint_rms_all_deg);
  for (const auto& s : e.sensor_error_deg) e.sensor_rms_run_deg.push_back(rms_of(s));
  return e;
}

}  // namespace hapticd::record

#include "drivers/glove/sim/truth_row.h"

#include <limits>

#include "engine/core/finger.h"
#include "engine/hand/hand_model.h"

namespace hapticd::glove::sim {

namespace {

constexpr const char* kAxes[3] = {"x", "y", "z"};
constexpr const char* kComponents[4] = {"w", "x", "y", "z"};

// scalar-first, w ≥ 0 (q and −q are the same rotation)
void put_quat(const Quat& q_in, double*& row) noexcept {
  Quat q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  *row++ = q.w();
  *row++ = q.x();
  *row++ = q.y();
  *row++ = q.z();
}

void put_vec(const Vec3& v, double*& row) noexcept {
  for (int k = 0; k < 3; ++k) *row++ = v(k);
}

}  // namespace

std::vector<TruthColumn> truth_columns(int sensor_count) {
  std::vector<TruthColumn> c;
  c.push_back({"tick", "", "loop tick index, 0-based (the row of ticks.bin with the same tick)"});
  c.push_back({"t_s", "s", "simulated time of the tick (tick / loop rate)"});
  c.push_back({"sample", "", "index of the glove's newest sample read by this tick, whose truth the row holds"});
  c.push_back({"sample_t_s", "s", "time of that sample (sample / glove rate)"});
  for (int k = 0; k < 3; ++k)
    c.push_back({std::string("p_W_palm_") + kAxes[k] + "_m", "m", "true palm origin, world (ENU)"});
  for (int k = 0; k < 4; ++k)
    c.push_back({std::string("q_WP_") + kComponents[k], "",
                 std::string("true palm orientation in ENU, component ") + kComponents[k]});
  for (int j = 0; j < hand::kNumJoints; ++j)
    c.push_back({std::string(hand::joint_name(j)), "rad", "true joint angle (engine/hand/README.md signs)"});
  for (int f = 0; f < kNumFingers; ++f) {
    const std::string n(kFingerNames[static_cast<size_t>(f)]);
    for (int k = 0; k < 3; ++k)
      c.push_back({"p_W_tip_" + n + "_" + kAxes[k] + "_m", "m", "true " + n + " fingertip, world (ENU)"});
  }
  for (int f = 0; f < kNumFingers; ++f) {
    const std::string n(kFingerNames[static_cast<size_t>(f)]);
    for (int k = 0; k < 3; ++k)
      c.push_back({"p_P_tip_" + n + "_" + kAxes[k] + "_m", "m", "true " + n + " fingertip, palm frame P"});
  }
  for (int s = 0; s < sensor_count; ++s)
    for (int k = 0; k < 4; ++k)
      c.push_back(
          {"q_WS_s" + std::to_string(s) + "_" + kComponents[k], "",
           "true orientation of sensor " + std::to_string(s) + " (as mounted) in ENU, component " + kComponents[k]});
  return c;
}

void fill_truth_row(const SimTruth& t, bool have_sample, std::uint64_t tick, double loop_rate_hz, double glove_rate_hz,
                    double* row) noexcept {
  *row++ = static_cast<double>(tick);
  *row++ = static_cast<double>(tick) / loop_rate_hz;
  const std::size_t rest = 2 + 3 + 4 + hand::kNumJoints + 2 * 3 * kNumFingers + 4 * std::size_t{t.sensor_count};
  if (!have_sample) {
    for (std::size_t i = 0; i < rest; ++i) *row++ = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  *row++ = static_cast<double>(t.sample_index);
  *row++ = static_cast<double>(t.sample_index) / glove_rate_hz;
  put_vec(t.X_WP.translation(), row);
  put_quat(Quat(t.X_WP.linear()), row);
  for (int j = 0; j < hand::kNumJoints; ++j) *row++ = t.q.rad[static_cast<size_t>(j)];
  for (int f = 0; f < kNumFingers; ++f) put_vec(t.p_W_tip[static_cast<size_t>(f)], row);
  const Pose X_PW = t.X_WP.inverse();
  for (int f = 0; f < kNumFingers; ++f) put_vec(X_PW * t.p_W_tip[static_cast<size_t>(f)], row);
  for (int s = 0; s < t.sensor_count; ++s) put_quat(t.q_WS[static_cast<size_t>(s)], row);
}

}  // namespace hapticd::glove::sim

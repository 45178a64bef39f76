// Cost of the hand stage per tick for the paper's 12-sensor glove:
//   BM_HandStep          joints (Eq. 6-7) + couplings + limits + forward kinematics + OpenXR joints
//   BM_FuseAndHandStep   12 orientation filters (one update each) + the above: the whole hand step
//                        (also gn-cf with 1 Gauss-Newton iteration, and robust + joint-constraint heading)
//   BM_FuseAndHandFilterStep `filter: hand`: 12 hand filters + the finger field check (engine/hand/mag_free.h)
//                        + the joint filter (engine/hand/joint_filter.h) + the above, with the
//                        joint-constraint heading of device layouts (1 s); compare with
//                        BM_FuseAndHandStep/robust_joint_heading of the same run
// Run: build/tests/bench/hand/hand_bench [--benchmark_filter=...]; target ≤ 10 µs per tick.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <memory>
#include <string>

#include "engine/hand/heading_constraint.h"
#include "engine/hand/joint_filter.h"
#include "engine/hand/joints.h"
#include "engine/hand/mag_free.h"

#include "engine/fusion/registry.h"

namespace {

using namespace hapticd;

// Sensor orientations of a slowly moving grasp, precomputed for a cycle of ticks.
struct Inputs {
  static constexpr int kTicks = 1000;
  hand::HandModel model = hand::make_hand_model({});
  std::array<std::array<Quat, kMaxSensors>, kTicks> q_WS{};
  std::array<std::array<Vec3, kMaxSensors>, kTicks> gyr{}, acc{}, mag{};
  Inputs() {
    for (int k = 0; k < kTicks; ++k) {
      hand::JointAngles q;
      const double s = std::sin(2.0 * kPi * k / kTicks);
      for (int f = 0; f < kNumFingers; ++f) {
        q(static_cast<Finger>(f), hand::Dof::kBaseFlexion) = 0.5 + 0.3 * s;
        q(static_cast<Finger>(f), hand::Dof::kMiddleFlexion) = 0.6 + 0.2 * s;
      }
      hand::apply_couplings(model, q);
      const Quat q_WP(Eigen::AngleAxisd(0.3 * s, Vec3(0.2, 0.3, 1.0).normalized()));
      hand::ideal_sensor_orientations(model, q, q_WP, q_WS[static_cast<size_t>(k)].data());
      for (int i = 0; i < model.layout.count; ++i) {
        const Quat& qs = q_WS[static_cast<size_t>(k)][static_cast<size_t>(i)];
        gyr[static_cast<size_t>(k)][static_cast<size_t>(i)] = Vec3(0.3 * s, -0.2, 0.1);
        acc[static_cast<size_t>(k)][static_cast<size_t>(i)] = qs.conjugate() * Vec3(0, 0, kStandardGravity_m_s2);
        mag[static_cast<size_t>(k)][static_cast<size_t>(i)] = qs.conjugate() * Vec3(0, 24.0, -40.0);
      }
    }
  }
};

const Inputs& inputs() {
  static const Inputs in;
  return in;
}

void BM_HandStep(benchmark::State& state) {
  const Inputs& in = inputs();
  hand::HandData data;
  int k = 0;
  for (auto _ : state) {
    hand::hand_step(in.model, data, in.q_WS[static_cast<size_t>(k)].data());
    benchmark::DoNotOptimize(data.pose.p_W_tip[1]);
    k = (k + 1) % Inputs::kTicks;
  }
  state.counters["sensors"] = in.model.layout.count;
}
BENCHMARK(BM_HandStep)->Unit(benchmark::kMicrosecond);

// params: filter parameters; joint_heading_tau_s > 0 adds the joint-constraint heading correction
void BM_FuseAndHandStep(benchmark::State& state, const char* filter, fusion::ParamMap params,
                        double joint_heading_tau_s) {
  const Inputs& in = inputs();
  const int n = in.model.layout.count;
  std::array<fusion::Filter, kMaxSensors> filters;
  for (int i = 0; i < n; ++i) filters[static_cast<size_t>(i)] = fusion::make_filter(filter, params, 1e-3);
  std::array<double, kMaxSensors> step{};
  hand::HandData data;
  int k = 0;
  for (auto _ : state) {
    const auto kk = static_cast<size_t>(k);
    for (int i = 0; i < n; ++i) {
      const auto ii = static_cast<size_t>(i);
      // the magnetometer runs at 75 Hz: a new sample on about one tick in 13
      const Vec3* m = (k % 13 == 0) ? &in.mag[kk][ii] : nullptr;
      filters[ii].update(in.gyr[kk][ii], in.acc[kk][ii], m, 1e-3);
      data.q_WS[ii] = filters[ii].q_WS();
    }
    if (joint_heading_tau_s > 0.0) {
      hand::joint_heading_steps(in.model, data.q_WS.data(), 1e-3, joint_heading_tau_s, step.data());
      for (int i = 0; i < n; ++i) {
        const auto ii = static_cast<size_t>(i);
        if (step[ii] == 0.0) continue;
        filters[ii].rotate_heading(step[ii]);
        data.q_WS[ii] = filters[ii].q_WS();
      }
    }
    hand::hand_step(in.model, data);
    benchmark::DoNotOptimize(data.pose.p_W_tip[1]);
    k = (k + 1) % Inputs::kTicks;
  }
  state.counters["sensors"] = n;
}
BENCHMARK_CAPTURE(BM_FuseAndHandStep, gn_cf, "gn-cf", {}, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FuseAndHandStep, gn_cf_1_iteration, "gn-cf", {{"iterations", 1}}, 0.0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FuseAndHandStep, madgwick, "madgwick", {}, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FuseAndHandStep, ekf, "ekf", {}, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FuseAndHandStep, robust, "robust", {}, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FuseAndHandStep, robust_joint_heading, "robust", {}, 1.0)->Unit(benchmark::kMicrosecond);

// What engine/loop's stage_joint_heading does for `filter: hand` after the fuse stage, on the benchmark's filters.
void BM_FuseAndHandFilterStep(benchmark::State& state) {
  const Inputs& in = inputs();
  const int n = in.model.layout.count;
  std::array<fusion::Filter, kMaxSensors> filters;
  for (int i = 0; i < n; ++i) filters[static_cast<size_t>(i)] = fusion::make_filter("hand", {}, 1e-3);
  std::array<double, kMaxSensors> step{};
  std::array<Vec3, kMaxSensors> mag_S_uT, w_S_rad;
  mag_S_uT.fill(Vec3::Zero());
  const hand::JointFilterParams params = hand::joint_filter_params(in.model.layout.id);
  hand::HandData data;
  data.joint_filter_on = true;
  int k = 0;
  for (auto _ : state) {
    const auto kk = static_cast<size_t>(k);
    for (int i = 0; i < n; ++i) {
      const auto ii = static_cast<size_t>(i);
      const Vec3* m = (k % 13 == 0) ? &in.mag[kk][ii] : nullptr;
      if (m != nullptr) mag_S_uT[ii] = *m;
      filters[ii].update(in.gyr[kk][ii], in.acc[kk][ii], m, 1e-3);
      data.q_WS[ii] = filters[ii].q_WS();
      w_S_rad[ii] = (in.gyr[kk][ii] - filters[ii].status().gyr_bias_rad_s) * 1e-3;
    }
    const bool palm_clean = !(filters[0].status().flags & fusion::kMagDisturbed);
    hand::mag_free_step(in.model, hand::MagFreeParams{}, data.q_WS.data(), mag_S_uT.data(), palm_clean, 1e-3,
                        data.mag_free);
    hand::joint_heading_steps(in.model, data.q_WS.data(), 1e-3, 1.0, step.data());
    for (int i = 0; i < n; ++i) {
      const auto ii = static_cast<size_t>(i);
      if (step[ii] == 0.0) continue;
      filters[ii].rotate_heading(step[ii]);
      data.q_WS[ii] = filters[ii].q_WS();
    }
    hand::joint_filter_step(in.model, params, data.q_WS.data(), w_S_rad.data(), data.mag_free.mag_used_mask, 1e-3,
                            data.joint_filter);
    hand::hand_step(in.model, data);
    benchmark::DoNotOptimize(data.pose.p_W_tip[1]);
    k = (k + 1) % Inputs::kTicks;
  }
  state.counters["sensors"] = n;
}
BENCHMARK(BM_FuseAndHandFilterStep)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

// Cost of the device stage per device and tick: force → pose → IK → servo angles → pulses (+ frame work
// every 20th tick), and of the pieces alone.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "engine/device/device.h"

namespace {
using namespace hapticd;
using namespace hapticd::device;

DeviceModel model(int n) {
  std::vector<DeviceParams> ps(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) ps[static_cast<size_t>(i)].finger = static_cast<Finger>(i);
  return make_device_model(ps, 1000.0);
}

void BM_DeviceStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const DeviceModel m = model(n);
  DeviceData d = make_device_data(m);
  int t = 0;
  for (auto _ : state) {
    for (size_t k = 0; k < static_cast<size_t>(n); ++k)
      d.f_F_N[k] = Vec3(0.3 * std::sin(t * 1e-3 + static_cast<double>(k)), 0.2, -0.9 - 0.5 * std::cos(t * 2e-3));
    device_step(m, d);
    benchmark::DoNotOptimize(d.servo);
    ++t;
  }
  state.counters["ns_per_device"] = benchmark::Counter(
      static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_DeviceStep)->Arg(1)->Arg(5);

void BM_InverseKinematics(benchmark::State& state) {
  const DeviceParams p;
  const KinematicCoefficients k = make_kinematic_coefficients(p.geometry);
  PlatformPose q{0.001, 0.1, -0.2};
  for (auto _ : state) {
    benchmark::DoNotOptimize(q);
    benchmark::DoNotOptimize(wire_lengths(k, p.geometry, q));
  }
}
BENCHMARK(BM_InverseKinematics);

void BM_ForwardKinematics(benchmark::State& state) {
  const DeviceParams p;
  const KinematicCoefficients k = make_kinematic_coefficients(p.geometry);
  const Wire3 l = wire_lengths(k, p.geometry, PlatformPose{0.0015, 0.3, -0.25});
  PlatformPose q;
  for (auto _ : state) {
    benchmark::DoNotOptimize(forward_kinematics(k, p.geometry, l, q));
    benchmark::DoNotOptimize(q);
  }
}
BENCHMARK(BM_ForwardKinematics);

}  // namespace

BENCHMARK_MAIN();

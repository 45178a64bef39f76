// Speed benchmark (Google Benchmark): ns per update of every filter on a realistic stream (rotating,
// magnetometer every tick as in BROAD), and VQF's C++ update (compiled from the PyPI wheel's sources
// when CMake found them) in the same binary; prints each filter's ratio to VQF at the end.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "engine/fusion/registry.h"
#ifdef HAPTICD_HAVE_VQF
#include "vqf.hpp"
#endif

using namespace hapticd;
using namespace hapticd::fusion;

namespace {

constexpr double kDt = 1.0 / 285.714;
struct Stream {
  std::vector<Vec3> gyr, acc, mag;
};

const Stream& stream() {
  static const Stream s = [] {
    Stream out;
    Quat q = Quat::Identity();
    for (int i = 0; i < 4096; ++i) {
      const double t = i * kDt;
      const Vec3 w(std::sin(t) * 1.5, std::cos(0.7 * t), 0.5 * std::sin(1.3 * t));
      out.gyr.push_back(w + Vec3(0.003, -0.002, 0.001));
      out.acc.push_back(q.conjugate() * Vec3(0, 0, 9.81) + Vec3(0.05 * std::sin(7 * t), 0, 0));
      out.mag.push_back(q.conjugate() * Vec3(0, 20, -40));
      q = integrate_gyro(q, w, kDt);
    }
    return out;
  }();
  return s;
}

void BM_Filter(benchmark::State& state, const std::string& name) {
  const Stream& s = stream();
  auto f = make_filter(name, {}, kDt);
  std::size_t i = 0;
  for (auto _ : state) {
    f.update(s.gyr[i], s.acc[i], &s.mag[i], kDt);
    benchmark::DoNotOptimize(f.q_WS());
    i = (i + 1) & 4095;
  }
}

#ifdef HAPTICD_HAVE_VQF
void BM_Vqf(benchmark::State& state) {
  const Stream& s = stream();
  VQFParams p;
  VQF vqf(p, kDt);
  std::size_t i = 0;
  double q[4];
  for (auto _ : state) {
    vqf.update(s.gyr[i].data(), s.acc[i].data(), s.mag[i].data());
    vqf.getQuat9D(q);
    benchmark::DoNotOptimize(q);
    i = (i + 1) & 4095;
  }
}
BENCHMARK(BM_Vqf);
#endif

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) ns_[r.benchmark_name()] = r.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const auto v = ns_.find("BM_Vqf");
    std::printf("\nns per update (and ratio to VQF's C++ update in this run):\n");
    for (const auto& [name, ns] : ns_) {
      if (v != ns_.end() && v->second > 0)
        std::printf("  %-20s %8.1f ns   %.2f x VQF\n", name.c_str(), ns, ns / v->second);
      else
        std::printf("  %-20s %8.1f ns\n", name.c_str(), ns);
    }
    if (v == ns_.end()) std::printf("  (VQF sources not found at configure time: no ratio)\n");
  }

 private:
  std::map<std::string, double> ns_;
};

}  // namespace

int main(int argc, char** argv) {
  for (const std::string& n : filter_names()) benchmark::RegisterBenchmark(("BM_Filter/" + n).c_str(), BM_Filter, n);
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}

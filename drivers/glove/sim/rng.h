// The simulated glove's own random numbers: the same seed gives the same stream on every platform
// and standard library. std::mt19937_64's output sequence is fixed by the C++ standard; the
// std::*_distribution implementations are not, so uniform and normal variates are built here.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <random>

#include "engine/core/math.h"

namespace hapticd::glove::sim {

// Marsaglia and Tsang's ziggurat for the standard normal, 128 layers, in Doornik's form ("An improved
// ziggurat method to generate normal random samples", 2005: R and V from there, the layer index and the
// uniform taken from disjoint bits). x[i] is layer i's right edge; ratio[i] = x[i+1] / x[i].
struct ZigguratTables {
  static constexpr int kLayers = 128;
  static constexpr double kR = 3.442619855899;       // start of the tail
  static constexpr double kV = 9.91256303526217e-3;  // area of every layer
  std::array<double, kLayers + 1> x{};
  std::array<double, kLayers> ratio{};
  ZigguratTables() {
    double f = std::exp(-0.5 * kR * kR);
    x[0] = kV / f;
    x[1] = kR;
    x[kLayers] = 0.0;
    for (int i = 2; i < kLayers; ++i) {
      x[i] = std::sqrt(-2.0 * std::log(kV / x[i - 1] + f));
      f = std::exp(-0.5 * x[i] * x[i]);
    }
    for (int i = 0; i < kLayers; ++i) ratio[i] = x[i + 1] / x[i];
  }
};
inline const ZigguratTables& ziggurat_tables() {
  static const ZigguratTables t;
  return t;
}

// splitmix64 (Steele, Lea, Flood 2014): derives independent stream seeds from one user seed.
constexpr uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Seed of stream `stream` (e.g. one per sensor and purpose) for user seed `seed`.
constexpr uint64_t stream_seed(uint64_t seed, uint64_t stream) {
  return splitmix64(splitmix64(seed) ^ splitmix64(stream + 1));
}

class Rng {
 public:
  // (both build the ziggurat's tables, once per process, here rather than at the first noise draw on
  // the loop thread)
  Rng() : engine_(0) { ziggurat_tables(); }
  explicit Rng(uint64_t seed) : engine_(seed) { ziggurat_tables(); }

  void reseed(uint64_t seed) {
    engine_.seed(seed);
    has_spare_ = false;
  }

  // Uniform on [0, 1) with 53 random bits.
  double uniform01() noexcept { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform01(); }

  // Standard normal by the Box–Muller transform (both variates used, the second cached).
  double normal() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform01();  // (0, 1]: log stays finite
    const double u2 = uniform01();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * kPi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * kPi * u2);
  }
  double normal(double stddev) noexcept { return stddev * normal(); }

  // Standard normal by the ziggurat: a table look-up and a compare for 98.8 % of the variates, about a
  // fifth of Box–Muller's cost. For the per-sample noise (every sensor's 9 to 12 variates per frame).
  // The one-off draws (sensor errors, placement, lengths) keep normal(), so that a seed's imperfect
  // glove stays the same hand.
  double fast_normal() noexcept {
    const ZigguratTables& z = ziggurat_tables();
    for (;;) {
      const uint64_t bits = engine_();
      const int i = static_cast<int>(bits & (ZigguratTables::kLayers - 1));
      const double u = 2.0 * (static_cast<double>(bits >> 11) * 0x1.0p-53) - 1.0;  // [−1, 1)
      if (std::abs(u) < z.ratio[static_cast<size_t>(i)]) return u * z.x[static_cast<size_t>(i)];
      if (i == 0) return tail(u < 0.0);
      const double xx = u * z.x[static_cast<size_t>(i)];
      const double xi = z.x[static_cast<size_t>(i)], xn = z.x[static_cast<size_t>(i) + 1];
      const double f0 = std::exp(-0.5 * (xi * xi - xx * xx));
      const double f1 = std::exp(-0.5 * (xn * xn - xx * xx));
      if (f1 + uniform01() * (f0 - f1) < 1.0) return xx;
    }
  }
  Vec3 fast_normal3(double stddev) noexcept {
    const double x = fast_normal();
    const double y = fast_normal();
    const double z = fast_normal();
    return Vec3(x, y, z) * stddev;
  }
  Vec3 normal3(double stddev) noexcept {
    const double x = normal(stddev);
    const double y = normal(stddev);
    const double z = normal(stddev);
    return {x, y, z};
  }

 private:
  // beyond ±R (Marsaglia 1964): R + an exponential, accepted under the normal's tail
  double tail(bool negative) noexcept {
    double x, y;
    do {
      x = std::log(1.0 - uniform01()) / ZigguratTables::kR;  // ≤ 0
      y = std::log(1.0 - uniform01());
    } while (-2.0 * y < x * x);
    return negative ? x - ZigguratTables::kR : ZigguratTables::kR - x;
  }

  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace hapticd::glove::sim

// The simulated glove's own random numbers: the same seed gives the same stream on every platform
// and standard library. std::mt19937_64's output sequence is fixed by the C++ standard; the
// std::*_distribution implementations are not, so uniform and normal variates are built here.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "engine/core/math.h"

namespace hapticd::glove::sim {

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
  Rng() : engine_(0) {}
  explicit Rng(uint64_t seed) : engine_(seed) {}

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
  Vec3 normal3(double stddev) noexcept {
    const double x = normal(stddev);
    const double y = normal(stddev);
    const double z = normal(stddev);
    return {x, y, z};
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace hapticd::glove::sim

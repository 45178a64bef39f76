#include "engine/device/skin.h"

#include <algorithm>
#include <cmath>

namespace hapticd::device {
namespace {

// Index i of the table segment [i, i+1] holding x (the last segment beyond the end).
int segment(const std::array<double, kMaxSkinTablePoints>& xs, int n, double x) noexcept {
  int i = 0;
  while (i + 2 < n && x >= xs[static_cast<size_t>(i + 1)]) ++i;
  return i;
}

double interp(const std::array<double, kMaxSkinTablePoints>& xs, const std::array<double, kMaxSkinTablePoints>& ys,
              int n, double x) noexcept {
  const int i = segment(xs, n, x);
  const auto a = static_cast<size_t>(i);
  const double t = (x - xs[a]) / (xs[a + 1] - xs[a]);
  return ys[a] + t * (ys[a + 1] - ys[a]);
}

}  // namespace

double skin_force_N(const SkinParams& s, double delta_m) noexcept {
  if (!(delta_m > 0.0)) return 0.0;
  switch (s.law) {
    case SkinLaw::kSerina:
      return s.serina_b_N_m / s.serina_m_1_m * std::expm1(s.serina_m_1_m * delta_m);
    case SkinLaw::kLinear:
      return s.linear_k_N_m * delta_m;
    case SkinLaw::kTable:
      return interp(s.table_delta_m, s.table_force_N, s.table_points, delta_m);
  }
  return 0.0;
}

double skin_indentation_m(const SkinParams& s, double force_N) noexcept {
  if (!(force_N > 0.0)) return 0.0;
  switch (s.law) {
    case SkinLaw::kSerina:
      return std::log1p(s.serina_m_1_m * force_N / s.serina_b_N_m) / s.serina_m_1_m;
    case SkinLaw::kLinear:
      return force_N / s.linear_k_N_m;
    case SkinLaw::kTable:
      return interp(s.table_force_N, s.table_delta_m, s.table_points, force_N);
  }
  return 0.0;
}

double skin_stiffness_N_m(const SkinParams& s, double delta_m) noexcept {
  const double d = std::max(0.0, delta_m);
  switch (s.law) {
    case SkinLaw::kSerina:
      return s.serina_b_N_m * std::exp(s.serina_m_1_m * d);
    case SkinLaw::kLinear:
      return s.linear_k_N_m;
    case SkinLaw::kTable: {
      const auto a = static_cast<size_t>(segment(s.table_delta_m, s.table_points, d));
      return (s.table_force_N[a + 1] - s.table_force_N[a]) / (s.table_delta_m[a + 1] - s.table_delta_m[a]);
    }
  }
  return 0.0;
}

}  // namespace hapticd::device

#include "engine/hand/heading_constraint.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace hapticd::hand {
namespace {

// One constraint b · Rz(ψ) a = 0 (a: a child axis in W, b: a parent axis in W), linearised at ψ = 0:
// f(ψ) ≈ f0 + g ψ with f0 = b·a and g = (a_x b_y − a_y b_x).
struct Linear {
  double f0 = 0.0, g = 0.0;
};
Linear constraint(const Vec3& a, const Vec3& b) { return {b.dot(a), a.x() * b.y() - a.y() * b.x()}; }

}  // namespace

void joint_heading_fixes(const HandModel& model, const Quat* q_WS, HeadingFix* fixes) {
  const SensorLayout& L = model.layout;
  for (int i = 0; i < L.count; ++i) fixes[i] = {};
  if (L.count == 0 || L.sensors[0].segment != kPalmSegment) return;
  const Quat q_WP = q_WS[0] * sensor_mount(model.layout, 0).conjugate();
  for (int f = 0; f < kNumFingers; ++f) {
    const auto F = static_cast<Finger>(f);
    const DigitGeometry& d = model.digits[static_cast<size_t>(f)];
    Mat3 R_W_parent = (q_WP * d.q_PB).toRotationMatrix();  // base frame B of the digit
    for (int k = 0; k < kSegmentsPerDigit; ++k) {
      const int s = L.sensor_of_segment[static_cast<size_t>(segment_index(F, k))];
      if (s < 0) break;  // an unsensed segment ends what the chain can say
      const Mat3 R_WG = (q_WS[s] * sensor_mount(model.layout, s).conjugate()).toRotationMatrix();
      double num = 0.0, den = 0.0;
      auto add = [&](const Linear& c) {
        num += c.g * c.f0;
        den += c.g * c.g;
      };
      if (k == 0) {
        add(constraint(R_WG.col(2), R_W_parent.col(1)));  // base joint: child z ⟂ base y (no twist)
      } else {
        add(constraint(R_WG.col(1), R_W_parent.col(0)));  // hinge about y: child y ⟂ parent x …
        add(constraint(R_WG.col(1), R_W_parent.col(2)));  // … and ⟂ parent z
      }
      fixes[s].observability = den;
      fixes[s].dpsi_rad = den > 1e-12 ? -num / den : 0.0;
      R_W_parent = R_WG;
    }
  }
}

void joint_heading_steps(const HandModel& model, const Quat* q_WS, double dt_s, double tau_s, double* dpsi_step_rad) {
  std::array<HeadingFix, kMaxSensors> fixes{};
  const int n = model.layout.count;
  for (int i = 0; i < n; ++i) dpsi_step_rad[i] = 0.0;
  if (!(tau_s > 0.0) || !(dt_s > 0.0)) return;
  joint_heading_fixes(model, q_WS, fixes.data());
  const double k = std::min(1.0, dt_s / tau_s);
  for (int i = 1; i < n; ++i) {
    const HeadingFix& fx = fixes[static_cast<size_t>(i)];
    if (fx.observability < kMinHeadingObservability || !std::isfinite(fx.dpsi_rad)) continue;
    dpsi_step_rad[i] = std::clamp(k * fx.dpsi_rad, -kMaxHeadingStep_rad, kMaxHeadingStep_rad);
  }
}

double default_joint_heading_tau_s(LayoutId layout) {
  return layout == LayoutId::kDevices11 || layout == LayoutId::kPrototype5 ? 1.0 : 0.0;
}

}  // namespace hapticd::hand

#include "drivers/glove/sim/pinch_motion.h"

#include <algorithm>

#include "engine/hand/calibration.h"
#include "engine/hand/kinematics.h"

namespace hapticd::glove::sim {

using hand::Dof;
using hand::JointAngles;

PinchMotion::PinchMotion(const hand::HandModel& truth, const Pose& X_WP) : truth_(truth), X_WP_(X_WP) {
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
        keys_.push_back({t, prev, q, kept > 0 ? f : -1});
        t += kMove_s;
        holds_.push_back({t + 0.6, t + kHold_s - 0.05, F});  // after the filters settle
        t += kHold_s;
        prev = q;
        ++kept;
      }
    }
  }
  keys_.push_back({t, prev, JointAngles{}, -1});
  duration_ = t + kMove_s + 0.5;
}

void PinchMotion::sample(double t, MotionSample& out) const noexcept {
  out.X_WP = X_WP_;
  out.q = JointAngles{};
  const Key* moving = nullptr;
  for (const Key& k : keys_) {
    if (t < k.t0) break;
    const double w = smootherstep7(std::clamp((t - k.t0) / kMove_s, 0.0, 1.0));
    for (size_t j = 0; j < hand::kNumJoints; ++j) out.q.rad[j] = (1 - w) * k.from.rad[j] + w * k.to.rad[j];
    moving = w < 1.0 ? &k : nullptr;
  }
  // the thumb follows the finger's tip from the interpolated thumb posture (a small, smooth correction)
  if (moving != nullptr && moving->keep_pinch > 0)
    (void)hand::solve_thumb_pinch(truth_, static_cast<Finger>(moving->keep_pinch), out.q);
}

}  // namespace hapticd::glove::sim

// What the joint estimation discarded and clamped (joints.h), kept per tick for the recording and the
// fit checks.
#pragma once

#include <array>
#include <cstdint>

#include "engine/hand/hand_model.h"

namespace hapticd::hand {

struct JointDiagnostics {
  uint32_t clamped_mask = 0;                   // bit j: joint j was outside Table I and was clamped
  std::array<double, kNumJoints> twist_rad{};  // discarded rotation: twist (2-DoF), off-axis angle (1-DoF)
  double max_twist_rad = 0.0;
};

}  // namespace hapticd::hand

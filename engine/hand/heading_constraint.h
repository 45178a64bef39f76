// Joint constraints observe the heading of a finger's sensors relative to their neighbours, without a
// magnetometer (after Laidig, Lehmann, Bégin, Seel, "Magnetometer-free realtime inertial motion tracking
// by exploitation of kinematic constraints in 2-DoF joints", EMBC 2019; the idea, not their code).
// A hinge (PIP, DIP, thumb MCP and IP) keeps the child's y axis on the parent's y axis; the base joints
// (MCP, thumb TM: flexion then abduction, Ry·Rz) keep the child's z axis perpendicular to the parent's
// y axis (no twist). A heading error of the child — a rotation about world z, which is what a disturbed
// magnetometer does — breaks these, except when the axes involved are vertical. So the heading error is
// measurable from the fused orientations alone, and the caller can feed a fraction of it back to the
// child's filter. This is how the hand stays right when the fingertip devices' motors bend the field.
#pragma once

#include "engine/hand/hand_model.h"

namespace hapticd::hand {

struct HeadingFix {
  double dpsi_rad = 0.0;       // rotation about world z that would satisfy the joint (linearised)
  double observability = 0.0;  // squared sensitivity of the constraint to the heading (0…1); ≈0: not observable
};

// For every sensor of the layout but the palm's, relative to the sensor of the parent segment (the
// palm for the first sensed segment of a digit; the joints in between must be sensed). Sensors without
// a sensed parent get {0, 0}. q_WS: fused orientations. Allocates nothing.
void joint_heading_fixes(const HandModel& model, const Quat* q_WS, HeadingFix* fixes);

// The heading turn to give each sensor's filter this tick (rad about world z, 0 for the palm and where
// the joint does not observe the heading): dt/tau of the fix, at most kMaxHeadingStep_rad. The caller
// applies it (fusion::rotate_heading). tau_s ≤ 0: all zero. Allocates nothing.
inline constexpr double kMinHeadingObservability = 0.05;
inline constexpr double kMaxHeadingStep_rad = 0.01;
void joint_heading_steps(const HandModel& model, const Quat* q_WS, double dt_s, double tau_s, double* dpsi_step_rad);

// 1 s for layouts whose sensors ride on fingertip devices (their magnetometers sit by the motors), else 0
// (off): where the field is clean, the magnetometer alone is better (bench tracking, hand/README).
double default_joint_heading_tau_s(LayoutId layout);

}  // namespace hapticd::hand

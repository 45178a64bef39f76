// Joint estimation from sensor orientations (seed paper Eq. (6)–(7)) and the hand stage of the loop.
//
// For every sensed segment G carrying sensor S: q_WG = q_WS ⊗ q_GS*, where q_GS is the sensor's mount
// on the segment (the layout's nominal mount, replaced by the zero-pose calibration; see calibration.h).
// The palm orientation is q_WP = q_WS_palm ⊗ q_GS_palm*.
// Relative quaternions between adjacent sensed segments:
//   base joint (TM / MCP):  q_BG0 = q_PB* ⊗ q_WP* ⊗ q_WG0       (B: the digit's rest base frame)
//   1-DoF joints:           q_G0G1 = q_WG0* ⊗ q_WG1,  q_G1G2 = q_WG1* ⊗ q_WG2
// With mounts calibrated at the zero pose this is Eq. (6)–(7) with the offset applied on the child side:
// q_PG(t) = q_PS(t) ⊗ q_PS(0)* ⊗ q_PG(0), which cancels the child sensor's misplacement exactly.
// Decomposition ("flexion then abduction", notes §5): a base joint's rotation, mirrored to the right hand
// for a left hand, is R = Ry(flexion)·Rz(abduction)·Rx(twist):
//   abduction = asin(R10), flexion = atan2(−R20, R00), twist = atan2(−R12, R11).
// The twist about the bone is discarded and reported (a glove-slip / fit diagnostic).
// 1-DoF joints: hinge projection onto the flexion axis y, θ = 2·atan2(q_y, q_w); the off-axis part of
// the rotation is discarded and its angle reported in the same diagnostic slot.
// Then Table I limits on the measured joints, the couplings (Eq. 4; Eq. 5 when the thumb distal is
// unsensed) from the limited values, and the limits again (clamping reported per joint). Joints of digits without
// sensors keep the value they had.
#pragma once

#include <array>
#include <cstdint>

#include "engine/hand/hand_model.h"
#include "engine/hand/joint_diagnostics.h"
#include "engine/hand/joint_filter.h"
#include "engine/hand/kinematics.h"
#include "engine/hand/mag_free.h"
#include "engine/hand/tracker_fusion.h"

namespace hapticd::hand {

// Joint angles from sensor orientations q_WS[0..layout.count). Writes q (sensed and coupled joints),
// q_WP and diagnostics. Real-time safe. It is measure_joints then finish_joints:
void estimate_joints(const HandModel& model, const Quat* q_WS, JointAngles& q, Quat& q_WP, JointDiagnostics& diag);
// The sensed joints of the orientations, before limits and couplings (joints of digits without sensors
// untouched); q_WP; the twist diagnostics.
void measure_joints(const HandModel& model, const Quat* q_WS, JointAngles& q, Quat& q_WP, JointDiagnostics& diag);
// Table I limits on the measured joints, the couplings from the limited values, the limits again;
// diag.clamped_mask and diag.max_twist_rad.
void finish_joints(const HandModel& model, JointAngles& q, JointDiagnostics& diag);

// Decomposition helpers (exposed for tests and calibration).
// Base joint rotation (right-hand convention) → flexion, abduction, twist.
void decompose_flexion_abduction(const Quat& q_BG, double& flex, double& abd, double& twist);
// Hinge projection onto y: returns the angle; off_axis gets the magnitude of the rest.
double hinge_angle(const Quat& q_rel, double& off_axis);

// ---- the hand stage -----------------------------------------------------------------------------

// Per-tick buffers of the hand stage (preallocated; the loop owns one per hand).
struct HandData {
  // inputs
  std::array<Quat, kMaxSensors> q_WS{};  // fused orientation of every sensor of the layout
  Vec3 p_W_wrist = Vec3::Zero();         // palm-frame origin in W (scene anchor, script or client)
  // outputs (hand_step)
  JointAngles q{};  // estimated, coupled, limited
  JointDiagnostics diag{};
  Quat q_WP = Quat::Identity();
  HandPose pose{};                   // segments, joints, fingertips (p_W_tip), OpenXR joints
  MagFreeState mag_free{};           // `filter: hand`: magnetometers used, singular joints (stage joint_heading)
  JointFilterState joint_filter{};   // `filter: hand`: the joints from gyroscopes and gravity (joint_filter.h)
  bool joint_filter_on = false;      // set by stage joint_heading when the scene's filter is `hand`
  Quat q_WP_imu = Quat::Identity();  // the palm orientation from the palm sensor alone (before tracker fusion)
  TrackerFusionState tracker{};      // hand.tracker: the palm-sensor history and the correction
};

// One tick: joints from data.q_WS, then forward kinematics placed at X_WP = (p_W_wrist, q_WP). With
// data.joint_filter_on (`filter: hand`), the joint filter's joints replace the measured ones; its
// measurement of this tick's q_WS (joint_filter.h) is used as it is. Allocates nothing, never throws.
void hand_step(const HandModel& model, HandData& data);
// As above with a VR tracker (tracker.enabled): the palm orientation fused with the tracker's
// (engine/hand/tracker_fusion.h) and, once a tracker pose arrived, the palm origin from it; t_s is the tick's time.
void hand_step(const HandModel& model, const TrackerFusionModel& tracker, double t_s, HandData& data);
// As above, copying q_WS[0..layout.count) into data first.
void hand_step(const HandModel& model, HandData& data, const Quat* q_WS);

// Sensor orientations that an exact glove would report for joint angles q and palm orientation q_WP
// (uses the model's mounts). For tests, calibration checks and the simulated ground truth.
void ideal_sensor_orientations(const HandModel& model, const JointAngles& q, const Quat& q_WP, Quat* q_WS);

}  // namespace hapticd::hand

// Forward kinematics of the hand model: every segment, joint and fingertip in the palm frame P and in
// the world W (X_WG = X_WP · X_PG), and the 26 OpenXR hand joints (pose + radius).
//
// Chain of digit f (frames in hand_model.h):
//   X_PG0 = T(p_P_base) · R(q_PB · Ry(flex_base) · Rz(±abd_base))      (thumb TM / finger MCP; + right, − left)
//   X_PG1 = X_PG0 · T(L0·x) · Ry(flex_middle)                          (thumb MCP / finger PIP)
//   X_PG2 = X_PG1 · T(L1·x) · Ry(flex_distal)                          (thumb IP / finger DIP)
//   X_P_tip = X_PG2 · T(L2·x)
// A joint's pose is the frame of the segment distal to it (its origin is the joint centre).
// OpenXR joint frames: −Z toward the fingertip along the bone, +Y dorsal, X = Y × Z, at the base of
// the named bone (R_G_xr has columns −y, z, −x of the segment frame), the same for both hands.
#pragma once

#include <array>
#include <string_view>

#include "engine/hand/hand_model.h"

namespace hapticd::hand {

// XR_HAND_JOINT_*_EXT order (notes/hand.md §6).
inline constexpr int kNumXrJoints = 26;
enum XrJoint : int {
  kXrPalm = 0,
  kXrWrist = 1,
  kXrThumbMetacarpal = 2,
  kXrThumbProximal = 3,
  kXrThumbDistal = 4,
  kXrThumbTip = 5,
  kXrIndexMetacarpal = 6,  // then proximal, intermediate, distal, tip; middle at 11, ring 16, little 21
};
// First OpenXR joint of a digit: thumb 2, index 6, middle 11, ring 16, little 21.
constexpr int xr_first_joint(Finger f) { return f == Finger::kThumb ? 2 : 6 + 5 * (static_cast<int>(f) - 1); }
// "palm", "wrist", "thumb_metacarpal", ..., "little_tip".
std::string_view xr_joint_name(int joint);
// The joint's parent along the hand's bones (the chains of rt/tf): palm -> wrist, palm -> <digit>_metacarpal ->
// ... -> <digit>_tip (thumb: metacarpal, proximal, distal, tip). -1 for the palm, whose parent is the world.
int xr_parent_joint(int joint);

// Fixed rotation from a segment frame G to the OpenXR joint frame of the same bone.
Quat q_G_xr();

struct HandPose {
  // palm frame P (filled by forward_kinematics)
  std::array<Pose, kNumSegments> X_PG{};    // segment frames; X_PG[kPalmSegment] = identity
  std::array<Pose, kNumFingers> X_P_tip{};  // fingertip: origin at the tip, axes of the distal segment
  std::array<Pose, kNumXrJoints> X_P_xr{};  // OpenXR joints in P
  std::array<double, kNumXrJoints> xr_radius_m{};
  // world W (filled by place_in_world)
  Pose X_WP = Pose::Identity();
  std::array<Pose, kNumSegments> X_WG{};
  std::array<Pose, kNumFingers> X_W_tip{};
  std::array<Vec3, kNumFingers> p_W_tip{};
  std::array<Pose, kNumXrJoints> X_W_xr{};
};

// Palm-frame kinematics for the given joint angles (used as given: apply couplings/limits first).
void forward_kinematics(const HandModel& model, const JointAngles& q, HandPose& out);
// World poses from the palm pose: X_WG = X_WP · X_PG.
void place_in_world(const Pose& X_WP, HandPose& out);
// Both of the above.
void forward_kinematics(const HandModel& model, const JointAngles& q, const Pose& X_WP, HandPose& out);
// The segments and fingertips only (X_PG, X_P_tip, X_WP, X_WG, X_W_tip, p_W_tip; the OpenXR joints are
// left as they were), the same numbers as forward_kinematics: for the simulated glove, which needs no
// OpenXR joints and computes a pose per sample.
void segment_kinematics(const HandModel& model, const JointAngles& q, const Pose& X_WP, HandPose& out);

// Fingertip of one digit in P (cheap; for calibration and inverse kinematics).
Vec3 fingertip_P(const HandModel& model, const JointAngles& q, Finger f);

// Rotation of the digit's first moving segment relative to its base frame B: Ry(flex)·Rz(±abd).
Quat base_joint_rotation(const HandModel& model, double flex_rad, double abd_rad);

}  // namespace hapticd::hand

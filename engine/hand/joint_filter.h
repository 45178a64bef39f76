// The joint-space half of `filter: hand`: the finger joints from gyroscopes and gravity, with the
// joints of the sensors' own orientations (robust, heading included) only as a slow reference, so that a
// finger magnetometer bent by a fingertip device's motor moves a joint by little.
//
// Each sensed joint is its own small filter in joint coordinates x (a hinge: θ; a 2-DoF base joint:
// flexion f and abduction a), relative to the sensed segment it hangs from (the palm for a base joint):
//  * predict: the relative rotation of the two segments over the tick, from their gyroscopes (the
//    tick's samples, bias removed: w = Σ (ω − b)·dt, body frames), projected on the joint's axes:
//      hinge about y:      Δθ = w_child,y − w_parent,y
//      base Ry(f)·Rz(σa):  w_rel = w_G0 − R_BG0ᵀ w_B = Δf (sin σa, cos σa, 0) + σΔa z
//  * correct toward gravity: up seen by the child must be up seen by the parent turned by the joint,
//    h(x) = R(x)ᵀ up_parent = up_child (both from the filters' inclinations, which no magnetic field
//    touches). A damped Gauss-Newton step, a fraction dt/gravity_tau_s of it per tick:
//      δ = (JᵀJ + λI)⁻¹ Jᵀ (up_child − h(x)),  x += min(1, dt/τ) δ.
//    Where gravity does not observe a direction (a hinge whose axis is vertical, a base joint turning
//    about gravity), JᵀJ is small there, the step does not move it and the gyroscopes carry it; the
//    joint is flagged singular (smallest eigenvalue of JᵀJ < min_observability).
//  * reference: x += dt/reference_tau_s · (x_orientation − x), x_orientation the joints of the filters'
//    orientations (joints.h measure_joints). It removes what the gyroscopes and gravity leave (the gyroscope
//    bias, a tilt error during long accelerations) over tens of seconds, slower than a device's field
//    changes with the pose. On layouts whose fingers carry no device (follow_clean), a joint whose two
//    magnetometers are verified clean (mag_free.h) follows x_orientation closely (follow_tau_s), and
//    gravity is not used: there the magnetometers are the better sensor.
//  * hinge axes from motion: a hinge lets the child turn about y only, so the x and z parts of the
//    relative rate are the child sensor's mount error left by the zero pose; each hinge child's mount is
//    turned to remove them (axis_tau_s; Laidig, Weygers, Seel, Sensors 2022, the idea, not their code).
// Ideas from Laidig, Lehmann, Bégin, Seel (EMBC 2019): the joint's kinematic constraint in place of the
// magnetometer. Written for this hand model.
#pragma once

#include <array>
#include <cstdint>

#include "engine/hand/hand_model.h"
#include "engine/hand/joint_diagnostics.h"

namespace hapticd::hand {

struct JointFilterParams {
  double gravity_tau_s = 3.0;          // gravity correction time constant (s)
  double damping = 0.02;               // λ of the damped step (unit-vector residual, rad²)
  double min_observability = 0.05;     // smallest eigenvalue of JᵀJ below which the joint is flagged singular
  double reference_tau_s = 10.0;       // pull toward the orientation joints (s); 0: never
  bool follow_clean = false;           // follow the orientation joints where both fields are clean …
  double follow_tau_s = 0.02;          // … with this time constant (s)
  double axis_tau_s = 5.0;             // learning time constant of each hinge child's mount (s)
  double axis_rate_floor_rad_s = 0.3;  // rotation rates well below this teach the mount little (noise floor)
  double max_axis_rad = 0.35;          // a learnt mount turn beyond this is discarded (back to the calibrated one)
  double max_increment_rad = 0.5;      // a rotation larger than this in one tick is not used (a glove gap)
};

// The defaults for a layout: follow_clean where the fingers carry no device (bench tracking: next to the
// devices a field of the right norm and dip can still point wrong, by up to 10° of joint).
JointFilterParams joint_filter_params(LayoutId layout);

inline std::array<Quat, kMaxSensors> identity_quats() {
  std::array<Quat, kMaxSensors> a;
  a.fill(Quat::Identity());
  return a;
}

struct JointFilterState {
  JointAngles q{};                           // the sensed joints (the others are not written)
  JointAngles q_orientation{};               // the joints of the filters' orientations (heading included), this tick,
                                             // before limits and couplings (joints.h measure_joints) …
  Quat q_WP_orientation = Quat::Identity();  // … with the palm's orientation …
  JointDiagnostics diag_orientation{};       // … and the twist diagnostics (hand_step uses all three)
  std::array<Quat, kMaxSensors> q_axis = identity_quats();      // each hinge child's mount turn learnt from motion
  std::array<Quat, kMaxSensors> mount_seen = identity_quats();  // the calibrated mount it was learnt on
  bool started = false;
  uint32_t singular_mask = 0;      // bit s: gravity did not observe the joint of sensor s's segment this tick
  uint32_t followed_mask = 0;      // bit s: that joint followed its clean orientation joints this tick
  uint32_t sensed_joint_mask = 0;  // bit j: joint j is estimated here (the others come from couplings)
};

// One tick. q_WS: the orientations the hand is built from (the model's calibrated mounts); w_S_rad: each
// sensor's rotation over the tick from its gyroscope, bias removed (sensor frame, rad); mag_clean_mask:
// bit s, sensor s's field is verified clean (MagFreeState::mag_used_mask). The first call starts every
// joint from gravity alone (full Gauss-Newton steps from the flat pose). Allocates nothing, never throws.
void joint_filter_step(const HandModel& model, const JointFilterParams& p, const Quat* q_WS, const Vec3* w_S_rad,
                       uint32_t mag_clean_mask, double dt_s, JointFilterState& state) noexcept;

}  // namespace hapticd::hand

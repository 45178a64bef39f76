// Ground-truth hand motions for the simulated glove: each is a pure function of time
// t → (palm pose X_WP, 20 joint angles) with a duration, smooth (C³ or better) so the glove's
// finite-difference derivatives are exact to the stencil's order. Every motion starts and ends at rest;
// beyond its duration it holds its last sample. Joint angles follow engine/hand's signs and couplings
// (DIP = 0.88·PIP everywhere; the thumb IP is its own joint, kept near 0.77·MCP).
//
// Names (scene option `motion`, README.md has the parameters):
//   still           hand flat and still, palm level (duration: MotionParams::duration_s, default 10 s)
//   calib_flat      the calibration's flat-and-still step: as still, 3 s
//   calib_pinch     flat, then the thumb tip pinching the index, middle, ring and little tips in turn
//                   (joint angles solved so the two fingertips meet on the true hand), 1.5 s holds
//   eight_fixed     Exp. 1: grasp held, palm along an eight-like path of 90 cm, orientation fixed
//   eight_follow    Exp. 1: as eight_fixed, the palm's heading following the path direction
//   index_flexion   Exp. 2: index MCP 0→60°, PIP 0→70° flexion-extension cycles (5 × 2 s)
//   index_abduction Exp. 2: index MCP ±20° abduction-adduction cycles, finger extended (5 × 2 s)
//   grasp_rotation  Exp. 3: grasp held, palm freely rotating (roll ±60°, pitch ±40°, yaw ±50°), 20 s
//   calib_rotate    the flat hand turned the same way (in-place magnetometer and gyroscope-scale calibration)
//   random          seeded natural motion within the limits: sums of sines per joint and for the palm
//                   (alias: natural)
//   a+b+...         the motions in turn, joined by 1 s smooth transitions
#pragma once

#include <memory>
#include <string_view>

#include "engine/core/math.h"
#include "engine/hand/hand_model.h"

namespace hapticd::glove::sim {

struct MotionSample {
  Pose X_WP = Pose::Identity();
  hand::JointAngles q{};
};

class Motion {
 public:
  virtual ~Motion() = default;
  virtual double duration_s() const noexcept = 0;
  // Pure function of t; t outside [0, duration] is clamped. Real-time safe.
  virtual void sample(double t_s, MotionSample& out) const noexcept = 0;
};
using MotionPtr = std::shared_ptr<const Motion>;

struct MotionParams {
  Vec3 p_W_palm = Vec3(0.0, 0.3, 1.0);   // palm origin at rest (m): in front of the user, 1 m up
  double heading_deg = 30.0;             // direction of the fingers (palm x), counter-clockwise from east
  uint64_t seed = 1;                     // for `random`
  double duration_s = 0.0;               // still/random/grasp_rotation/calib_rotate length; 0 = the motion's default
  double eight_length_m = 0.90;          // Exp. 1 path length (paper: about 90 cm)
  double eight_follow_gain = 1.0 / 3.0;  // eight_follow: palm yaw = gain × turn of the path tangent
  double transition_s = 1.0;             // smooth join between motions of a sequence
};

// Hand flat (all joints zero) and the gentle grasp of a light object used by Exp. 1 and 3.
hand::JointAngles flat_pose();
hand::JointAngles grasp_pose();

// Thumb–finger pinch joint angles on this hand: thumb tip and finger tip meet (residual < 0.1 mm),
// within the limits, DIP coupled. Throws RuntimeFailure if it does not converge.
hand::JointAngles pinch_pose(const hand::HandModel& model, Finger finger);

// Builds a motion from its name (see above). Throws InputError for an unknown name.
MotionPtr make_motion(std::string_view spec, const hand::HandModel& model, const MotionParams& params = {});

// The motions in turn with smooth transitions of `transition_s`.
MotionPtr make_sequence(std::initializer_list<MotionPtr> parts, double transition_s = 1.0);
MotionPtr make_sequence(std::vector<MotionPtr> parts, double transition_s = 1.0);

// Arc length of the eight-like path (Gerono lemniscate x = a·sin s, y = a/2·sin 2s) for a = 1.
double eight_unit_length();

// Quintic/septic ease: 0 → 1 on [0, 1] with zero first, second and third derivatives at both ends.
double smootherstep7(double x) noexcept;

}  // namespace hapticd::glove::sim

// Kinematics of the 3-wire platform, reduced 3-DoF model q = (d, α, β): lateral x/y and yaw are left
// to the springs and the finger (three wires cannot fix six DoF).
//   p = (0, 0, h0 − d)             mobile platform centre in F; d > 0 presses it toward the nail
//   R = R_x(α) R_y(β)               its orientation; its normal n = R e_z
//   l_i = p + R b_i − a_i,  L_i = ‖l_i‖   (inverse kinematics, i = 0, 1, 2)
// Servo maps (per wire): wire length L ↔ servo angle θ (rad from neutral, positive winds the wire in)
// ↔ pulse width (µs). Forward kinematics inverts the chain by Newton on q.
#pragma once

#include <array>
#include <cstdint>

#include "engine/core/math.h"
#include "engine/device/params.h"

namespace hapticd::device {

struct PlatformPose {
  double d_m = 0.0;        // press toward the nail along −z_F, m
  double alpha_rad = 0.0;  // rotation about x_F
  double beta_rad = 0.0;   // rotation about y_F (applied first)
};

using Wire3 = std::array<double, 3>;

// Derived once from Geometry (make_coefficients): attachment points and rest values.
struct KinematicCoefficients {
  std::array<Vec3, 3> a_F{};      // wire guides on the static platform, F, m
  std::array<Vec3, 3> b_P{};      // attachments on the mobile platform, platform frame, m
  Wire3 rest_length_m{};          // L_i at the rest pose
  double horn_rest_span_m = 0.0;  // kHorn: horn tip to guide distance at rest, m
};

KinematicCoefficients make_kinematic_coefficients(const Geometry& g);

// Rotation from the device frame F to the carrying segment frame G (Geometry::p_GF_m gives the origin).
Mat3 rotation_GF() noexcept;
// A force given in the carrying segment's frame G (e.g. render's f_F when its q_W_tip is the segment's
// orientation) expressed in the device frame F: (x, −y, −z).
inline Vec3 f_F_from_f_G(const Vec3& f_G) noexcept { return Vec3(f_G.x(), -f_G.y(), -f_G.z()); }
// Position of servo motor i in the segment frame G, m (for the simulated glove's magnetic dipoles).
Vec3 motor_position_G(const Geometry& g, int i) noexcept;

Mat3 platform_rotation(const PlatformPose& q) noexcept;
// Unit normal of the mobile platform n = R e_z (the pad-facing side pushes along −n).
Vec3 platform_normal(const PlatformPose& q) noexcept;

// Inverse kinematics: wire lengths (m) for a pose.
Wire3 wire_lengths(const KinematicCoefficients& k, const Geometry& g, const PlatformPose& q) noexcept;

// Forward kinematics: the pose whose wire lengths are lengths_m, by Newton from guess (the rest pose by
// default). Returns false if it did not converge to 1e-12 m within max_iterations (pose = last iterate).
bool forward_kinematics(const KinematicCoefficients& k, const Geometry& g, const Wire3& lengths_m, PlatformPose& pose,
                        const PlatformPose& guess = {}, int max_iterations = 30) noexcept;

// Wire length ↔ servo angle (rad from neutral; positive winds wire in). length_to_angle returns false
// when the length is beyond the horn's monotonic branch (the angle is then clamped to the branch end).
bool length_to_angle(const KinematicCoefficients& k, const Geometry& g, int wire, double length_m,
                     double& angle_rad) noexcept;
double angle_to_length(const KinematicCoefficients& k, const Geometry& g, int wire, double angle_rad) noexcept;

// Servo angle ↔ pulse width (no clamping here).
double angle_to_pulse_us(const ServoCalibration& c, double angle_rad) noexcept;
double pulse_to_angle_rad(const ServoCalibration& c, double pulse_us) noexcept;

// Force → pose (the control law). Clamps ‖f‖ to f_max, tilts the platform so that its pad-facing normal
// −n turns toward f (within a cone of half-angle tilt_max·min(1, ‖f‖/tilt_full_force)), and presses by
// d = gap·min(1, F_n/engage) + g⁻¹(F_n), F_n = ‖f‖·cos(angle between f and −n), F_n ≥ 0.
enum PoseFlags : uint32_t {
  kPoseForceClamped = 1u << 0,   // ‖f‖ > f_max: scaled down to f_max
  kPoseTiltClamped = 1u << 1,    // the wanted tilt was beyond the cone: only the projection is rendered
  kPoseNotRenderable = 1u << 2,  // f points away from the pad (pulls): nothing is rendered
};
struct PoseFromForce {
  PlatformPose pose;
  double f_normal_N = 0.0;  // force the platform presses on the pad with, along −n, N
  uint32_t flags = 0;       // PoseFlags
};
PoseFromForce pose_from_force(const DeviceParams& p, const Vec3& f_F_N) noexcept;

}  // namespace hapticd::device

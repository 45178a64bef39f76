// Parameters of one 3-wire fingertip device (geometry, skin, servos, rendering). Every default is
// documented in engine/device/README.md with the values that must come from the hardware.
//
// Device frame F (the frame of f_F): origin at the centre of the static platform on the nail;
// z_F points from the nail toward the finger pad (palmar), x_F along the finger toward the tip,
// y_F = z_F × x_F. The mobile platform sits under the pad at p = (0, 0, h0) at rest. f_F is the force
// the virtual object exerts on the finger, expressed in F: a press on the pad has f_F.z < 0.
#pragma once

#include <array>
#include <string>

#include "engine/core/finger.h"
#include "engine/core/math.h"

namespace hapticd::device {

// Fingertip-skin normal force–indentation law F = g(δ).
enum class SkinLaw {
  kSerina,  // F = (b/m)(e^{mδ} − 1) (Serina et al. 1997): stiffness b + mF rises with force
  kLinear,  // F = k δ
  kTable,   // piecewise linear through measured (δ, F) points, per user; last slope extrapolated
};
inline constexpr int kMaxSkinTablePoints = 16;

struct SkinParams {
  SkinLaw law = SkinLaw::kSerina;
  double serina_b_N_m = 300.0;                              // stiffness at zero indentation, N/m (0.3 N/mm)
  double serina_m_1_m = 1000.0;                             // exponential rate, 1/m: 1.8 N/mm at 1.5 N
  double linear_k_N_m = 500.0;                              // kLinear stiffness, N/m
  std::array<double, kMaxSkinTablePoints> table_delta_m{};  // strictly increasing, first 0
  std::array<double, kMaxSkinTablePoints> table_force_N{};  // strictly increasing, first 0
  int table_points = 0;
};

// How a servo takes in wire.
enum class Actuation {
  kSpool,  // the wire winds on a pulley of radius r_p: θ = (L0 − L)/r_p
  kHorn,   // the wire is tied to a horn tip (radius r_h) and runs through a guide at D_c from the axis
};

struct Geometry {
  // Where the device sits on the segment G that carries it (the distal phalanx; engine/hand frames: x
  // along the bone, z dorsal). F's origin in G; F is G turned by π about x (z_F = −z_G, y_F = −y_G).
  Vec3 p_GF_m = Vec3(0.012, 0.0, 0.007);
  double motor_radius_m = 0.008;       // servo motors (their magnets) around z_F at the wire angles φ_i, m
  double motor_height_m = 0.006;       // ... and this far dorsal of the static platform, m
  double phi0_rad = deg_to_rad(90.0);  // angle of attachment 0 about z_F from x_F; the others +120°, +240°
  double r_static_m = 0.010;           // radius of the wire guides a_i on the static (nail) platform, m
  double r_mobile_m = 0.010;           // radius of the attachments b_i on the mobile (pad) platform, m
  double rest_height_m = 0.020;        // static-to-mobile platform distance at rest (zero force), m
  Actuation actuation = Actuation::kSpool;
  double spool_radius_m = 0.005;            // kSpool: pulley radius r_p, m
  double horn_radius_m = 0.010;             // kHorn: horn tip radius r_h, m
  double horn_guide_m = 0.020;              // kHorn: horn axis to wire guide D_c, m (> r_h)
  double horn_rest_rad = deg_to_rad(90.0);  // kHorn: horn angle from the guide direction at rest,
                                            // inside (0, π): the monotonic branch
};

// Hobby servo model (defaults: Hitec HS-5035HD, check the datasheet of yours).
struct ServoModel {
  std::string name = "HS-5035HD";
  double speed_deg_s = 600.0;  // no-load speed (0.10 s/60° at 4.8 V)
  double range_deg = 60.0;     // usable travel either side of neutral, deg
};

// One servo's calibration (per-device calibration file): pulse = neutral + direction·us_per_deg·θ[°].
struct ServoCalibration {
  double neutral_us = 1500.0;  // pulse at the rest pose (θ = 0), µs
  double us_per_deg = 10.0;    // µs per degree (Hitec: 400 µs for 40°), > 0
  double min_us = 900.0;       // calibrated range, µs: every command is clamped into it
  double max_us = 2100.0;
  int direction = 1;  // +1: a longer pulse winds the wire in (shortens it); −1: the reverse
};

struct RenderParams {
  double f_max_N = 1.5;                    // rated maximum force, N (enforced again here)
  double tilt_max_rad = deg_to_rad(30.0);  // platform tilt limit (angle of its normal from z_F)
  double tilt_full_force_N = 0.2;          // the tilt limit grows linearly from 0 to tilt_max up to
                                           // this force, so tiny noisy forces never swing the platform
  double contact_gap_m = 0.0;              // pad-to-platform gap at rest, m (0: resting on the pad)
  double engage_force_N = 0.05;            // the gap is closed linearly up to this force, N
  double force_cutoff_hz = 20.0;           // first-order low-pass of f_F at the loop rate (0: off),
                                           // anti-aliasing before the servo frame decimation
  double frame_hz = 50.0;                  // servo PWM frame rate, Hz
  double slew_deg_s = 600.0;               // servo command slew limit, deg/s (0: none)
};

struct DeviceParams {
  Finger finger = Finger::kIndex;  // the finger carrying the device
  std::string name = "index";      // label for logs and recorded columns
  Geometry geometry;
  SkinParams skin;
  ServoModel servo;
  std::array<ServoCalibration, 3> calibration{};
  RenderParams render;
};

// Throws InputError naming the offending key (e.g. "devices[0].geometry.r_static_m: must be > 0").
void validate(const DeviceParams& p, const std::string& where = "device");

}  // namespace hapticd::device

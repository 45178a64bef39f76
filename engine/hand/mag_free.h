// The hand-level estimator of `filter: hand`: finger joints that do not depend on the finger
// magnetometers. Every sensor keeps its own orientation filter (fusion::HandFilter, robust inside);
// this stage decides which magnetometers the filters may use and turns the finger headings so that the
// joints' kinematic constraints hold (heading_constraint.h: a hinge's axis is the same line in both
// segments, a 2-DoF base joint has no twist — Laidig et al., EMBC 2019, the idea, not their code):
//  * the palm's heading comes from the palm magnetometer (farthest from the devices' motors), with the
//    filter's own disturbance rejection;
//  * a finger magnetometer is used only while its field is verified clean: its norm and dip in W within
//    a tolerance of the reference (the palm's undisturbed field) for at least clean_min_s;
//  * each finger segment's heading relative to its parent is pulled onto the constraint with time
//    constant tau_s; where the joint does not observe it (axis vertical, no excitation) it is held on
//    the gyroscope alone (no correction) and the sensor is flagged singular.
// Which sensors used their magnetometer and which were singular is in MagFreeState (HandData::mag_free).
#pragma once

#include <array>
#include <cstdint>

#include "engine/hand/hand_model.h"

namespace hapticd::hand {

struct MagFreeParams {
  double tau_s = 0.05;              // relative-heading time constant of the joint constraint (s)
  double max_step_rad = 0.02;       // largest heading turn per tick (rad)
  double min_observability = 0.05;  // below: singular phase, heading held (heading_constraint.h)
  double clean_norm_frac = 0.03;    // a finger field is clean within this fraction of the reference norm …
  double clean_dip_rad = 0.035;     // … and this far from the reference dip (rad, ≈ 2°)
  double clean_min_s = 1.0;         // … continuously for this long
  double current_tau_s = 0.05;      // low-pass of each sensor's norm and dip (s)
  double ref_tau_s = 2.0;           // low-pass of the palm's field into the reference (s)
};

struct MagFreeState {
  std::array<double, kMaxSensors> norm_uT{}, dip_rad{};  // low-passed field of each sensor in W
  std::array<double, kMaxSensors> clean_s{};             // how long each field has been clean
  double ref_norm_uT = 0.0, ref_dip_rad = 0.0;           // the reference field (palm, undisturbed)
  bool ref_valid = false;
  uint32_t mag_used_mask = 0;  // bit s: sensor s's magnetometer feeds its filter (palm: bit 0)
  uint32_t singular_mask = 0;  // bit s: the joint does not observe s's heading this tick (held on gyro)
};

// One tick. q_WS: fused orientations; mag_S_uT: each sensor's latest calibrated field (sensor frame);
// palm_mag_clean: the palm filter does not flag a disturbance. Writes state (masks included) and the
// heading turn for each sensor's filter (rad about world z; 0 for the palm). Allocates nothing.
void mag_free_step(const HandModel& model, const MagFreeParams& p, const Quat* q_WS, const Vec3* mag_S_uT,
                   bool palm_mag_clean, double dt_s, MagFreeState& state, double* dpsi_step_rad) noexcept;

}  // namespace hapticd::hand

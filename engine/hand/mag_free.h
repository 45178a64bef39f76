// The finger field check of `filter: hand`: which finger magnetometers see a clean field. A field is
// clean while its norm and dip in W stay within a tolerance of the reference (the palm's undisturbed
// field, low-passed) for at least clean_min_s. The palm's is always used (its filter rejects
// disturbances itself). On layouts whose fingers carry no device, the joint filter (joint_filter.h)
// follows the joints of two clean sensors' orientations; next to the devices it does not, because a
// field of the right norm and dip can still point the wrong way (bench tracking: up to 10° of joint).
// The mask is in HandData::mag_free (and the recording's mag_clean_mask column).
#pragma once

#include <array>
#include <cstdint>

#include "engine/hand/hand_model.h"

namespace hapticd::hand {

struct MagFreeParams {
  double clean_norm_frac = 0.03;  // a finger field is clean within this fraction of the reference norm …
  double clean_dip_rad = 0.035;   // … and this far from the reference dip (rad, ≈ 2°)
  double clean_min_s = 1.0;       // … continuously for this long
  double current_tau_s = 0.05;    // low-pass of each sensor's norm and dip (s)
  double ref_tau_s = 2.0;         // low-pass of the palm's field into the reference (s)
};

struct MagFreeState {
  std::array<double, kMaxSensors> norm_uT{}, dip_rad{};  // low-passed field of each sensor in W
  std::array<double, kMaxSensors> clean_s{};             // how long each field has been clean
  double ref_norm_uT = 0.0, ref_dip_rad = 0.0;           // the reference field (palm, undisturbed)
  bool ref_valid = false;
  uint32_t mag_used_mask = 0;  // bit s: sensor s's field is clean (palm: bit 0, always)
};

// One tick. q_WS: fused orientations; mag_S_uT: each sensor's latest calibrated field (sensor frame);
// palm_mag_clean: the palm filter does not flag a disturbance. Writes state. Allocates nothing.
void mag_free_step(const HandModel& model, const MagFreeParams& p, const Quat* q_WS, const Vec3* mag_S_uT,
                   bool palm_mag_clean, double dt_s, MagFreeState& state) noexcept;

}  // namespace hapticd::hand

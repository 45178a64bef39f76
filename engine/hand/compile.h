// Scene `hand:` → the hand's part of the Model: the hand model (sizes or explicit lengths, layout), its
// calibration file applied, the wrist anchor and the joint-heading time constant. Called by
// loop::compile, which also hands the calibration's gyroscope terms to the fusion part.
#pragma once

#include <optional>

#include "engine/core/math.h"
#include "engine/hand/calibration.h"
#include "engine/hand/hand_model.h"
#include "engine/hand/tracker_fusion.h"
#include "engine/scene/spec.h"

namespace hapticd::hand {

// The scene's hand as a model, before any calibration (lengths scaled from hand length/breadth or given
// per finger). The simulated glove builds its true hand from this.
HandModel model_from_scene(const scene::HandSpec& h);

struct Compiled {
  HandModel model;                             // calibration applied
  std::optional<HandCalibration> calibration;  // the scene's calibration file, if any
  Vec3 p_W_wrist_anchor = Vec3::Zero();
  double joint_heading_tau_s = 0.0;  // 0 = off
  TrackerFusionModel tracker;        // hand.tracker (enabled = the section is present)
};

// Throws InputError (a calibration file that does not match the hand names the file).
Compiled compile(const scene::HandSpec& h);

}  // namespace hapticd::hand

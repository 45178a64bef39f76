// The pinch step of the hand calibration as a motion: the thumb meets each finger in several postures
// (the paper: "moving the fingers" while pinching), each held. Postures are solved on the true hand.
// Between two postures of the same finger the tips stay together, as the routine asks of the user
// (engine/calibrate/README.md step 4): the finger moves and the thumb follows it (solved each sample).
#pragma once

#include <vector>

#include "drivers/glove/sim/motions.h"
#include "engine/hand/hand_model.h"
#include "engine/hand/joints.h"

namespace hapticd::glove::sim {

class PinchMotion final : public Motion {
 public:
  struct Hold {
    double t0, t1;  // when the pose is held (after the filters settle), s from the motion's start
    Finger finger;
  };
  // truth: the true hand; X_WP: the palm's pose, fixed while the fingers move
  PinchMotion(const hand::HandModel& truth, const Pose& X_WP);
  double duration_s() const noexcept override { return duration_; }
  void sample(double t, MotionSample& out) const noexcept override;
  const std::vector<Hold>& holds() const { return holds_; }

 private:
  // slow moves: a guided pinch keeps the gyros well inside ±250 °/s
  static constexpr double kMove_s = 2.0, kHold_s = 1.5;
  struct Key {
    double t0;
    hand::JointAngles from, to;
    int keep_pinch = -1;  // a finger both postures pinch: the thumb is kept on its tip during the move
  };
  hand::HandModel truth_;
  Pose X_WP_;
  std::vector<Key> keys_;
  std::vector<Hold> holds_;
  double duration_ = 0.0;
};

}  // namespace hapticd::glove::sim

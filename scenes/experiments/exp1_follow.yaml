# Seed paper Exp. 1: the hand moves along an eight-like path, the palm turning with the path.
# Run by `hapticd bench tracking --experiment exp1_follow` (engine/experiments/tracking.h): the simulated glove
# goes through the calibration script (flat and still, turning, pinches), then this trial motion;
# tracking is scored against the simulator's exact truth. `hapticd run` plays the trial alone.
# Format reference: engine/scene/README.md.
format: hapticd-scene/1
name: exp1_follow
description: "Seed paper Exp. 1: the hand moves along an eight-like path, the palm turning with the path."

hand:
  side: right
  sensor_layout: paper-12

glove:
  driver: sim
  options: {motion: eight_follow, devices: none}

filter:
  name: gn-cf

loop:
  rate_hz: 1000
  clock: offline
  duration_s: 30

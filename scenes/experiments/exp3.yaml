# Seed paper Exp. 3: the palm turns freely while the hand holds a grasp (no devices).
# Run by `hapticd bench tracking --experiment exp3` (engine/experiments/tracking.h): the simulated glove
# goes through the calibration script (flat and still, turning, pinches), then this trial motion;
# tracking is scored against the simulator's exact truth. `hapticd run` plays the trial alone.
# Format reference: engine/scene/README.md.
format: hapticd-scene/1
name: exp3
description: "Seed paper Exp. 3: the palm turns freely while the hand holds a grasp (no devices)."

hand:
  side: right
  sensor_layout: paper-12

glove:
  driver: sim
  options: {motion: grasp_rotation, devices: none}

filter:
  name: gn-cf

loop:
  rate_hz: 1000
  clock: offline
  duration_s: 30

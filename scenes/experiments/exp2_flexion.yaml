# Seed paper Exp. 2: index finger flexion-extension, the palm still.
# Run by `hapticd bench tracking --experiment exp2_flexion` (engine/experiments/tracking.h): the simulated glove
# goes through the calibration script (flat and still, turning, pinches), then this trial motion;
# tracking is scored against the simulator's exact truth. `hapticd run` plays the trial alone.
# Format reference: engine/scene/README.md.
format: hapticd-scene/1
name: exp2_flexion
description: "Seed paper Exp. 2: index finger flexion-extension, the palm still."

hand:
  side: right
  sensor_layout: paper-12

glove:
  driver: sim
  options: {motion: index_flexion, devices: none}

filter:
  name: gn-cf

loop:
  rate_hz: 1000
  clock: offline
  duration_s: 30

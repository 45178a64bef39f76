# Seed paper Exp. 3 with the fingertip devices' magnets next to the finger sensors.
# Run by `hapticd bench tracking --experiment exp3_devices` (engine/experiments/tracking.h): the simulated glove
# goes through the calibration script (flat and still, turning, pinches), then this trial motion;
# tracking is scored against the simulator's exact truth. `hapticd run` plays the trial alone.
# Format reference: engine/scene/README.md.
format: hapticd-scene/1
name: exp3_devices
description: "Seed paper Exp. 3 with the fingertip devices' magnets next to the finger sensors."

hand:
  side: right
  sensor_layout: devices-11

glove:
  driver: sim
  options: {motion: grasp_rotation, devices: auto}

filter:
  name: gn-cf

loop:
  rate_hz: 1000
  clock: offline
  duration_s: 30

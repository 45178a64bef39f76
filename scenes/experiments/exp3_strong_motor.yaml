# Seed paper Exp. 3 with the fingertip devices, their motors four times as strong (0.02 A·m², the
# strong end of notes §4's 0.005–0.03): the finger magnetometers' field bent four times as far.
# Run by `hapticd bench tracking --experiment exp3_strong_motor` (engine/experiments/tracking.h): the
# simulated glove goes through the calibration script (flat and still, turning, pinches), then this
# trial motion; tracking is scored against the simulator's exact truth. Format: engine/scene/README.md.
format: hapticd-scene/1
name: exp3_strong_motor
description: "Exp. 3 with the fingertip devices' motors at 0.02 A·m² (four times the default)."

hand:
  side: right
  sensor_layout: devices-11

glove:
  driver: sim
  options: {motion: grasp_rotation, devices: auto, dipole_moment_Am2: 0.02}

filter:
  name: hand

loop:
  rate_hz: 1000
  clock: offline
  duration_s: 30

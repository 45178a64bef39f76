# Ten minutes of continuous natural hand motion (every joint and the palm moving, random sines of
# 0.05–0.8 Hz) with the fingertip devices: does the tracking drift? bench tracking reports the joint
# RMSE of the trial's first and last minute (joint_rmse_minute_deg) besides the whole trial's.
# Run by `hapticd bench tracking --experiment natural_10min_devices` (engine/experiments/tracking.h):
# the calibration script first, then this trial. Format: engine/scene/README.md.
format: hapticd-scene/1
name: natural_10min_devices
description: "Ten minutes of natural hand motion next to the fingertip devices (drift check)."

hand:
  side: right
  sensor_layout: devices-11

glove:
  driver: sim
  options: {motion: natural, duration_s: 600, devices: auto}

filter:
  name: hand

loop:
  rate_hz: 1000
  clock: offline
  duration_s: 630

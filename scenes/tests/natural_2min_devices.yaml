# Two minutes of natural hand motion next to the fingertip devices: the shortest trial for which
# `hapticd bench tracking` reports the first and the last minute's joint RMSE (joint_rmse_minute_deg).
# Used by the hand_bench_tracking_minutes test (tests/hand/CMakeLists.txt). Format: engine/scene/README.md.
format: hapticd-scene/1
name: natural_2min_devices
description: "Two minutes of natural hand motion with the devices (bench tracking's minute figures)."

hand:
  side: right
  sensor_layout: devices-11

glove:
  driver: sim
  options: {motion: natural, duration_s: 120, devices: auto}

filter:
  name: hand

loop:
  rate_hz: 1000
  clock: offline
  duration_s: 150

# Ground truth in recordings (tests/app/truth_cli_test.cpp): an ideal simulated glove (no noise, no
# sensor errors or misplacement, no devices) on the paper's 12-sensor layout, natural motion, 3 s offline.
format: hapticd-scene/1
name: sim-truth
hand:
  side: right
  hand_length_m: 0.190
  hand_breadth_m: 0.085
  sensor_layout: paper-12
  wrist: {position: [-0.15, 0, 0.86]}
glove:
  driver: sim
  options: {motion: random, noise: false, imperfections: false, devices: none, heading_deg: 0}
filter: {name: gn-cf}
loop: {rate_hz: 1000, clock: offline, duration_s: 3, seed: 5}

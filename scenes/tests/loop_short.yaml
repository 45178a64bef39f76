# Loop tests (tests/app): no glove (a scripted index fingertip instead), no devices, 2 s offline at 1 kHz.
format: hapticd-scene/1
name: loop-short
glove: {driver: none}
script:
  index: {motion: press, start: [0.0, 0.0, 0.80], depth_m: 0.01, period_s: 1.0}
loop: {rate_hz: 1000, clock: offline, duration_s: 2, seed: 3}

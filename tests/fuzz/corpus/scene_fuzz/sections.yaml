format: hapticd-scene/1
hand:
  side: left
  hand_length_m: 0.2
  link_lengths: {index: [0.07, 0.05, 0.03, 0.02], thumb: [0.05, 0.04, 0.03]}
  sensor_layout: devices-11
  wrist: {position: [0, 0, 1], rpy_deg: [90, 0, 0]}
glove:
  driver: sim
  options: {seed: 42, motion: random, inclination_deg: 60, palm_position_m: [0, 0.5, 1], noise: false}
filter: {name: madgwick, params: {beta: 0.05}}
devices:
  - {finger: thumb}
  - {finger: middle, driver: "serial:/dev/ttyUSB1@115200", max_force_n: 1.0, geometry: {base_radius_m: 0.02}}
loop: {rate_hz: 500, clock: offline, duration_s: 10, seed: 9}
outputs: {record: runs/x, plots: true, dds: {enabled: true, domain_id: 7, rates: {hand: 100}}}
script:
  index:
    waypoints:
      - {t_s: 0, position: [0, 0, 0.1]}
      - {t_s: 2, position: [0, 0, 0.0]}
  thumb: {motion: press, start: [0.1, 0, 0.2], depth_m: 0.02, period_s: 1}

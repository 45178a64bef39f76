# Invalid in several ways at once; every error is reported.
format: hapticd-scene/1
materials:
  soft: {stiffness: -10, static_friction: 0.2, dynamic_friction: 0.5}
entities:
  - name: a
    collider: {type: spere, radius: 0.1}
  - name: a
    collider: {type: box, half_extents: [0.1, 0.1]}
    material: sofft
hand:
  side: middle
  sensor_layout: paper-13
glove:
  driver: serial
devices:
  - {finger: index}
  - {finger: index, max_force_n: 0}
loop: {rate_hz: fast, clock: offline, duration_s: -1}
outptus: {plots: true}

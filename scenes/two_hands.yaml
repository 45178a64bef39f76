# Two hands in one scene (engine/scene/README.md "Two hands"): a right and a left hand, each with its own
# simulated glove, filter and fingertip devices, rest flat on one light tray on the table and press on it
# together. One contact world: both hands' proxies touch the same tray, and the dynamics step feels both
# hands' forces. Run: build/hapticd run scenes/two_hands.yaml --offline --record /tmp/two_hands
format: hapticd-scene/1
name: two_hands
description: a right and a left hand, sim gloves, 2 devices each, pressing on one tray

materials:
  default: {stiffness: 500, damping: 0.5, static_friction: 0.4, dynamic_friction: 0.3}
  wood:    {stiffness: 800, damping: 1.0, static_friction: 0.5, dynamic_friction: 0.4}

entities:
  - name: floor
    collider: {type: plane, normal: [0, 0, 1], offset: 0}

  - name: table                          # top surface at z = 0.75 m
    transform: {position: [0.10, 0, 0.73]}
    collider: {type: box, half_extents: [0.40, 0.40, 0.02]}
    material: wood

  - name: tray                           # the object both hands hold: 40 x 50 cm, 2 cm thick, 300 g
    transform: {position: [0.10, 0, 0.76]}
    collider: {type: box, half_extents: [0.20, 0.25, 0.01]}
    rigid_body: {type: dynamic, mass: 0.3}
    material: wood

hands:
  - hand:
      side: right
      sensor_layout: paper-12
      wrist: {position: [-0.10, -0.12, 0.772]}
    glove:
      driver: sim
      options: {seed: 7, motion: still, palm_position_m: [-0.10, -0.12, 0.772], heading_deg: 0}
    filter: {name: gn-cf}
    devices:
      - {finger: thumb, driver: sim, max_force_n: 1.5}
      - {finger: index, driver: sim, max_force_n: 1.5}
  - hand:
      side: left
      sensor_layout: paper-12
      wrist: {position: [-0.10, 0.12, 0.772]}
    glove:
      driver: sim
      options: {seed: 8, motion: still, palm_position_m: [-0.10, 0.12, 0.772], heading_deg: 0}
    filter: {name: gn-cf}
    devices:
      - {finger: thumb, driver: sim, max_force_n: 1.5}
      - {finger: index, driver: sim, max_force_n: 1.5}

loop:
  rate_hz: 1000
  clock: offline
  duration_s: 5
  seed: 7

outputs:
  plots: false

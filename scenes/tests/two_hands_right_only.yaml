# scenes/two_hands.yaml with its right hand only (same world, glove, devices): the one-hand side of a
# side-by-side real-time comparison, e.g.
#   hapticd run scenes/two_hands.yaml --realtime --duration 10
#   hapticd run scenes/tests/two_hands_right_only.yaml --realtime --duration 10
format: hapticd-scene/1
name: two_hands_right_only
description: the right hand of two_hands.yaml alone (sim glove, 2 devices) pressing on the tray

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

loop:
  rate_hz: 1000
  clock: offline
  duration_s: 5
  seed: 7

outputs:
  plots: false

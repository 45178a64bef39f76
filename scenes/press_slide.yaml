# Press and slide (offline force-rendering test): the index fingertip presses on a block (1 N), slides
# along it (stick, then slip at μ_d), presses deeper past the device's rating (saturation at 1.5 N),
# slides back and lifts off. `hapticd run scenes/press_slide.yaml` records forces and servo commands
# into runs/press_slide and plots them; `hapticd compare` checks them against a golden recording.
format: hapticd-scene/1
name: press_slide
description: index fingertip presses, slides (stick/slip) and saturates on a block; scripted, no glove

materials:
  default: {stiffness: 500, damping: 0.0, static_friction: 0.6, dynamic_friction: 0.4}

entities:
  - {name: floor, collider: {type: plane, normal: [0, 0, 1], offset: 0}}
  - name: block                          # top face at z = 0.02 m
    transform: {position: [0, 0, 0.01]}
    collider: {type: box, half_extents: [0.05, 0.03, 0.01]}

# fingertip centre (8 mm sphere): touches the top face at z = 0.028
script:
  index:
    waypoints:
      - {t_s: 0.0, position: [-0.02, 0, 0.040]}
      - {t_s: 0.3, position: [-0.02, 0, 0.026]}     # 2 mm deep: 1 N
      - {t_s: 0.6, position: [-0.02, 0, 0.026]}
      - {t_s: 1.6, position: [0.00, 0, 0.026]}      # slide +x at 20 mm/s: stick to 0.6 N, then slip at 0.4 N
      - {t_s: 1.9, position: [0.00, 0, 0.0235]}     # 4.5 mm deep: 2.25 N wanted, saturates at 1.5 N
      - {t_s: 2.2, position: [0.00, 0, 0.0235]}
      - {t_s: 3.2, position: [-0.02, 0, 0.0235]}    # slide back: stick, then slip, saturated
      - {t_s: 3.5, position: [-0.02, 0, 0.040]}     # lift off

devices:
  - {finger: index, driver: sim, max_force_n: 1.5}

loop: {rate_hz: 1000, clock: offline, duration_s: 3.6, seed: 1}

outputs: {plots: true}

# The demo scene (README, first command): a right hand wearing the simulated glove reaches over a
# table and touches four objects with the thumb, index and middle fingertips, each wearing a
# 3-wire fingertip device. Format reference: engine/scene/README.md.
format: hapticd-scene/1
name: demo
description: table with a sphere, a cylinder, a bumpy mesh and a light box; right hand, sim glove, 3 devices

materials:
  default: {stiffness: 500, damping: 0.5, static_friction: 0.4, dynamic_friction: 0.3}
  wood:    {stiffness: 800, damping: 1.0, static_friction: 0.5, dynamic_friction: 0.4}
  rubber:  {stiffness: 300, damping: 2.0, static_friction: 0.9, dynamic_friction: 0.7}
  foam:    {stiffness: 150, damping: 0.5, static_friction: 0.6, dynamic_friction: 0.5}
  metal:   {stiffness: 1500, damping: 1.0, static_friction: 0.3, dynamic_friction: 0.2}

entities:
  - name: floor
    collider: {type: plane, normal: [0, 0, 1], offset: 0}
    material: default

  - name: table                          # top surface at z = 0.75 m
    transform: {position: [0.10, 0, 0.73]}
    collider: {type: box, half_extents: [0.40, 0.30, 0.02]}
    material: wood

  - name: ball                           # under the middle finger
    transform: {position: [0.04, 0, 0.79]}
    collider: {type: sphere, radius: 0.04}
    material: rubber

  - name: can                            # on the thumb side (+y is radial for a right hand)
    transform: {position: [0.03, 0.08, 0.79], rpy_deg: [0, 0, 0]}
    collider: {type: cylinder, radius: 0.03, height: 0.08}
    material: metal

  - name: blob                           # 5120-triangle mesh, under the ring and little fingers
    transform: {position: [0.02, -0.07, 0.79], orientation: [0.9659258, 0, 0, 0.2588190]}   # 30° about z
    collider: {type: mesh, file: meshes/blob.obj}
    material: foam

  - name: crate                          # a light box just beyond the fingertips, for the fingers to push
    transform: {position: [0.09, -0.01, 0.775]}
    collider: {type: box, half_extents: [0.025, 0.025, 0.025]}
    rigid_body: {type: dynamic, mass: 0.1}
    material: {stiffness: 400, damping: 1.0, static_friction: 0.5, dynamic_friction: 0.4}

  - name: pointer                        # kinematic: a VR client moves it (hapticd/command SET_OBJECT_POSE)
    transform: {position: [0.30, 0.25, 0.80]}
    collider: {type: sphere, radius: 0.015}
    rigid_body: {type: kinematic}

  - name: hand_start                     # a pure frame (no collider): the wrist anchor, for a client's avatar
    transform: {position: [-0.15, 0, 0.86]}

hand:
  side: right
  hand_length_m: 0.190
  hand_breadth_m: 0.085
  sensor_layout: paper-12
  wrist: {position: [-0.15, 0, 0.86]}    # palm down, fingers along +x, until a VR tracker sends a pose

glove:
  driver: sim
  # natural (seeded random) finger and palm motion; the simulated palm rests at the wrist anchor
  options: {seed: 7, motion: random, palm_position_m: [-0.15, 0, 0.86], heading_deg: 0}

filter:
  name: gn-cf

devices:
  - {finger: thumb, driver: sim, max_force_n: 1.5}
  - {finger: index, driver: sim, max_force_n: 1.5}
  - {finger: middle, driver: sim, max_force_n: 1.5}

loop:
  rate_hz: 1000
  clock: realtime
  duration_s: 10
  seed: 7

outputs:
  plots: false
  dds: {enabled: false, domain_id: 0}

# Benchmark scene for `hapticd bench render`: five scripted fingertips pressing and sliding on twelve
# colliders of every type, including the 5,120-triangle blob mesh, a dynamic crate and a kinematic lid.
format: hapticd-scene/1
name: bench_render
description: 5 fingertips, 12 colliders (plane, boxes, spheres, cylinder, capsule, 5120-triangle mesh), dynamic and kinematic bodies

materials:
  default: {stiffness: 500, damping: 0.5, static_friction: 0.5, dynamic_friction: 0.4}
  rubber:  {stiffness: 300, damping: 1.0, static_friction: 0.9, dynamic_friction: 0.7}
  metal:   {stiffness: 1500, damping: 1.0, static_friction: 0.3, dynamic_friction: 0.2}

entities:
  - {name: floor, collider: {type: plane, normal: [0, 0, 1], offset: 0}}
  - name: table                          # top at z = 0.75 m
    transform: {position: [0.10, 0, 0.73]}
    collider: {type: box, half_extents: [0.40, 0.30, 0.02]}
  - name: ball
    transform: {position: [0.04, 0, 0.79]}
    collider: {type: sphere, radius: 0.04}
    material: rubber
  - name: can
    transform: {position: [0.03, 0.08, 0.79]}
    collider: {type: cylinder, radius: 0.03, height: 0.08}
    material: metal
  - name: blob                           # 5120 triangles
    transform: {position: [0.05, -0.08, 0.80], orientation: [0.9659258, 0, 0, 0.2588190]}
    collider: {type: mesh, file: meshes/blob.obj}
  - name: crate
    transform: {position: [0.20, 0, 0.775]}
    collider: {type: box, half_extents: [0.025, 0.025, 0.025]}
    rigid_body: {type: dynamic, mass: 0.1}
  - name: peg
    transform: {position: [0.25, 0.15, 0.795]}
    collider: {type: capsule, radius: 0.015, height: 0.06}
  - name: block_left
    transform: {position: [-0.10, 0.15, 0.76]}
    collider: {type: box, half_extents: [0.03, 0.03, 0.01]}
  - name: block_right
    transform: {position: [-0.10, -0.15, 0.76]}
    collider: {type: box, half_extents: [0.03, 0.03, 0.01]}
  - name: plate                          # 3 mm thin plate
    transform: {position: [0.30, -0.15, 0.7515]}
    collider: {type: box, half_extents: [0.05, 0.05, 0.0015]}
    material: metal
  - name: lid
    transform: {position: [-0.20, 0, 0.80]}
    collider: {type: box, half_extents: [0.03, 0.03, 0.005]}
    rigid_body: {type: kinematic}
  - name: pebble
    transform: {position: [0.35, 0.10, 0.77]}
    collider: {type: sphere, radius: 0.02}

script:
  thumb:  {motion: press, start: [0.03, 0.08, 0.843], depth_m: 0.012, period_s: 1.0}   # can top
  index:  {motion: press, start: [0.05, -0.08, 0.875], depth_m: 0.030, period_s: 1.0}  # into the mesh
  middle: {motion: press, start: [0.04, 0.0, 0.845], depth_m: 0.015, period_s: 1.0}    # ball
  ring:   {motion: slide, start: [-0.05, -0.25, 0.756], depth_m: 0.10, period_s: 2.0}  # along the table
  little: {motion: press, start: [0.30, -0.15, 0.77], depth_m: 0.03, period_s: 1.0}    # through the thin plate

devices:
  - {finger: thumb, driver: sim}
  - {finger: index, driver: sim}
  - {finger: middle, driver: sim}
  - {finger: ring, driver: sim}
  - {finger: little, driver: sim}

loop: {rate_hz: 1000, clock: offline, duration_s: 10, seed: 1}

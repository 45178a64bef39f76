format: hapticd-scene/1
materials:
  wood: &w {stiffness: 800, damping: 1.5, static_friction: 0.5, dynamic_friction: 0.4}
  copy: *w
entities:
  - name: table
    transform: {position: [0.1, 0.2, 0.73], rpy_deg: [0, 0, 90]}
    collider: {type: box, half_extents: [0.4, 0.3, 0.02]}
    material: wood
  - name: ball
    transform: {position: [0, 0, 1], orientation: [0, 1, 0, 0]}
    collider: {type: sphere, radius: 0.04}
    rigid_body: {type: dynamic, mass: 0.2}
    material: {stiffness: 300, static_friction: 0.9}
  - name: pill
    collider: {type: capsule, radius: 0.01, height: 0.05}
    rigid_body: {type: kinematic}
  - name: can
    collider: {type: cylinder, radius: 0.03, height: 0.08}
  - name: floor
    collider: {type: plane, normal: [0, 0, 2], offset: -0.5}
  - name: m
    collider: {type: mesh, file: meshes/blob.obj, scale: 0.001}
glove: {driver: none}
script: {ring: {motion: slide, start: [0, 0, 0]}}

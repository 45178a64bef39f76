# Invalid: a dynamic body's mass must be > 0 (line 8, column 13).
format: hapticd-scene/1
entities:
  - name: crate
    collider: {type: box, half_extents: [0.02, 0.02, 0.02]}
    rigid_body:
      type: dynamic
      mass: -0.5

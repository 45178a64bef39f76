# Invalid: 'stifness' is a typo of 'stiffness' (line 8, column 7).
format: hapticd-scene/1
entities:
  - name: ball
    collider: {type: sphere, radius: 0.04}
    material:
      damping: 1.0
      stifness: 300

# Invalid: radius must be a number (line 6, column 38).
format: hapticd-scene/1
entities:
  - name: ball
    transform: {position: [0, 0, 0.1]}
    collider: {type: sphere, radius: big}

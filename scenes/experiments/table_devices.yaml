# Natural hand motion for a minute with the fingertip devices, over a steel table: a fixed magnetic
# object 15 cm below the palm's rest position (a 0.5 A·m² dipole pointing down, about 30 µT at the palm,
# and changing by several µT over the hand's reach), so the room's field itself varies with position.
# Run by `hapticd bench tracking --experiment table_devices` (engine/experiments/tracking.h): the
# calibration script first (on the same table), then this trial. Format: engine/scene/README.md.
format: hapticd-scene/1
name: table_devices
description: "Natural motion for 60 s with the devices, over a steel table (a fixed dipole below the hand)."

hand:
  side: right
  sensor_layout: devices-11

glove:
  driver: sim
  options:
    motion: natural
    duration_s: 60
    devices: auto
    world_dipole_position_m: [0.0, 0.3, 0.85]
    world_dipole_moment_Am2: [0.0, 0.0, -0.5]

filter:
  name: hand

loop:
  rate_hz: 1000
  clock: offline
  duration_s: 90

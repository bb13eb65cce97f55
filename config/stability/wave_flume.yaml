# yaml-language-server: $schema=../../sph_ros/scene/scene.schema.json
name: stab_wave_flume
description: >
  Extreme wavemaker: a piston in a 0.2 m deep, 2.4 m flume ending on a 1:4 beach, moved with an
  amplitude near the depth (stroke 0.36 m, amplitude 0.18 m = 0.9 depth, T = 2 s). The rows that
  drive it from an external controller override the script with kind none and call
  PistonDrive.command directly.
dimensions: 2
resolution:
  dx: 0.02
physics:
  alpha: 0.05
time:
  t_end: 4.0
tank:
  min: [0.0, 0.0]
  max: [2.4, 0.6]
fluid:
  - min: [0.0, 0.0]
    max: [2.4, 0.2]
slopes:
  - {start: [1.6, 0.0], end: [2.4, 0.2]}
wavemakers:
  - name: piston
    x: 0.3
    script: {kind: sine, stroke: 0.36, period: 2.0, ramp: 0.5}
    limits: {stroke: 0.2, velocity: 1.0, acceleration: 10.0}
    command: {timeout: 100.0, fallback: hold}
measurements:
  gauges:
    - {name: g1, x: 1.0}
output:
  mcap: false
  rerun: false

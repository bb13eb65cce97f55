# yaml-language-server: $schema=../../sph_ros/scene/scene.schema.json
name: stab_dam_break
description: >
  The seed's 2D dam break (column L = 0.146 m wide, 2L tall, tank 0.8 m; Koshizuka & Oka 1996) at a
  coarse L/10, with a pressure probe at the foot of the far wall to see the impact and its noise.
  Base scene of the stiff-EOS, dt-sweep, resolution and stabiliser rows of `sph-ros stability`.
dimensions: 2
resolution:
  dx: 0.0146            # L / 10
physics:
  alpha: 0.05
time:
  t_end: 0.5
tank:
  min: [0.0, 0.0]
  max: [0.8, 0.45]
  walls: [bottom, left, right]
fluid:
  - min: [0.0, 0.0]
    max: [0.146, 0.292]
measurements:
  pressure_probes:
    - {name: far_wall, point: [0.79, 0.02]}
output:
  mcap: false
  rerun: false

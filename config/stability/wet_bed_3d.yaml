# yaml-language-server: $schema=../../sph_ros/scene/scene.schema.json
name: stab_wet_bed_3d
description: >
  Thin layer in 3D: the seed's 3D dam break (Yeh & Petroff) has a 1 cm wet bed downstream of its
  reservoir. Here a narrow slice of it: a 0.15 m long, 0.15 m deep reservoir in a 0.6 x 0.1 x 0.3 m
  tank collapses onto a 1 cm bed, a single particle deep at dx = 1 cm.
dimensions: 3
resolution:
  dx: 0.01
physics:
  alpha: 0.05
  reference_depth: 0.15
time:
  t_end: 0.4
tank:
  min: [0.0, 0.0, 0.0]
  max: [0.6, 0.1, 0.3]
fluid:
  - min: [0.0, 0.0, 0.0]
    max: [0.15, 0.1, 0.15]
  - min: [0.15, 0.0, 0.0]
    max: [0.6, 0.1, 0.01]
output:
  mcap: false
  rerun: false

# yaml-language-server: $schema=../../sph_ros/scene/scene.schema.json
name: stab_wet_bed
description: >
  Thin layer: a 0.2 m wide, 0.15 m tall column collapses onto a 1 cm wet bed (the depth of the
  seed's 3D case, Yeh & Petroff), two particles deep at dx = 5 mm.
dimensions: 2
resolution:
  dx: 0.005
physics:
  alpha: 0.05
  reference_depth: 0.15
time:
  t_end: 0.5
tank:
  min: [0.0, 0.0]
  max: [1.0, 0.3]
fluid:
  - min: [0.0, 0.0]
    max: [0.2, 0.15]
  - min: [0.2, 0.0]
    max: [1.0, 0.01]
output:
  mcap: false
  rerun: false

# yaml-language-server: $schema=../../sph_ros/scene/scene.schema.json
name: stab_tall_dam_break_column
description: >
  The tall dam break (H = 0.6 m column, 1.6 m dry tank) onto a 0.12 m wide, 0.24 m tall solid
  column standing on the floor at x = 0.9 m: the bore hits its face, jets up and over it.
dimensions: 2
resolution:
  dx: 0.02
physics:
  alpha: 0.05
time:
  t_end: 1.0
tank:
  min: [0.0, 0.0]
  max: [1.6, 0.9]
  walls: [bottom, left, right]
fluid:
  - min: [0.0, 0.0]
    max: [0.3, 0.6]
structures:
  - name: column
    min: [0.9, 0.0]
    max: [1.02, 0.24]
measurements:
  pressure_probes:
    - {name: column_face, point: [0.89, 0.03]}
output:
  mcap: false
  rerun: false

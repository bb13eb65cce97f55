# yaml-language-server: $schema=../../sph_ros/scene/scene.schema.json
name: stab_tall_dam_break_wall
description: >
  Violent impact: a 0.3 m wide, H = 0.6 m tall water column collapses along a 1.6 m dry tank and
  hits its far wall at about 2 sqrt(g H) = 4.9 m/s (Ritter front speed). Pressure probe at the
  foot of the wall.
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
measurements:
  pressure_probes:
    - {name: far_wall, point: [1.59, 0.03]}
output:
  mcap: false
  rerun: false

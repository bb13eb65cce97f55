# yaml-language-server: $schema=../sph_ros/scene/scene.schema.json
name: dam_break_3d
description: >
  3D dam break on a dry bed: a 0.4 x 0.6 x 0.3 m water block (the Yeh & Petroff reservoir, without
  the column) released at t = 0 in a 1.6 x 0.6 x 0.5 m tank.
dimensions: 3
resolution:
  dx: 0.025
physics:
  alpha: 0.05
time:
  t_end: 0.6
tank:
  min: [0.0, 0.0, 0.0]
  max: [1.6, 0.6, 0.5]
fluid:
  - min: [0.0, 0.0, 0.0]
    max: [0.4, 0.6, 0.3]
measurements:
  gauges:
    - {name: downstream, x: 1.0, y: 0.3}
  probes:
    - {name: bed, point: [0.9, 0.3, 0.03]}
output:
  sample_every: 0.01
  particles_every: 0.05

# yaml-language-server: $schema=../sph_ros/scene/scene.schema.json
name: bench_dam_break_2d
description: >
  Benchmark 2D dam break, the geometry of PySPH's dam_break_2d example: a 1 m x 2 m water column in a
  4 m x 4 m tank. `sph-ros bench` sets resolution.dx to reach each particle count.
dimensions: 2
resolution:
  dx: 0.02
  boundary_layers: 4    # as PySPH's example
physics:
  alpha: 0.05
time:
  t_end: 1.0
tank:
  min: [0.0, 0.0]
  max: [4.0, 4.0]
  walls: [bottom, left, right]
fluid:
  - min: [0.0, 0.0]
    max: [1.0, 2.0]
output:
  mcap: false
  rerun: false

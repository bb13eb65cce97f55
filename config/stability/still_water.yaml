# yaml-language-server: $schema=../../sph_ros/scene/scene.schema.json
name: stab_still_water
description: >
  Long rest: water 0.2 m deep in a 0.6 m tank, started hydrostatic (seed eq. 17), for 10 s of
  simulated time. It must stay at rest (spurious speeds below 1% of sqrt(g H) = 0.014 m/s) and its
  surface must not drift.
dimensions: 2
resolution:
  dx: 0.02
physics:
  alpha: 0.05
time:
  t_end: 10.0
tank:
  min: [0.0, 0.0]
  max: [0.6, 0.35]
fluid:
  - min: [0.0, 0.0]
    max: [0.6, 0.2]
measurements:
  gauges:
    - {name: centre, x: 0.3}
output:
  mcap: false
  rerun: false

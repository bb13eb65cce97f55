# yaml-language-server: $schema=../sph_ros/scene/scene.schema.json
name: still_water_2d
description: >
  Water at rest, 0.5 m deep in a 1 m tank, started from the hydrostatic density (seed eq. 17). It must
  stay at rest: spurious speeds well below sqrt(g H) and the bottom pressure at rho0 g H.
dimensions: 2
resolution:
  dx: 0.02
physics:
  alpha: 0.05
time:
  t_end: 2.0
tank:
  min: [0.0, 0.0]
  max: [1.0, 0.7]
fluid:
  - min: [0.0, 0.0]
    max: [1.0, 0.5]
measurements:
  gauges:
    - {name: centre, x: 0.5}
  probes:
    - {name: mid, point: [0.5, 0.25]}
  pressure_probes:
    - {name: near_bed, point: [0.5, 0.052]}
output:
  sample_every: 0.05
  particles_every: 0.1

# yaml-language-server: $schema=../../scene/scene.schema.json
name: hydrostatic_2d
description: >
  Validation of the measurements against hydrostatics: water 0.5 m deep at rest, started from the
  hydrostatic density (seed eq. 17), against a measured wall (structure `wall`, its wetted face at
  x = 1.0 m) and over a submerged box on the bed (structure `box`, 0.2 m wide, 0.1 m tall). Known
  answers, per metre of width: wall force F_x = rho0 g H^2 / 2, box F_z = -rho0 g (H - 0.1) 0.2 (its
  sides cancel, its foot is not wetted), pressure rho0 g (H - z) at the probes, the surface at H.
  H, 0.1 and 0.2 are multiples of every dx `sph-ros validate` uses, so the lattice fills exactly.
dimensions: 2
resolution:
  dx: 0.025
physics:
  alpha: 0.05
time:
  t_end: 1.0
tank:
  min: [0.0, 0.0]
  max: [1.1, 0.7]
  walls: [bottom, left]
fluid:
  - min: [0.0, 0.0]
    max: [1.0, 0.5]
structures:
  - name: wall
    min: [1.0, 0.0]
    max: [1.1, 0.7]       # two boundary rows thick at the coarsest dx (0.05 m)
    reference_point: [1.0, 0.0]
  - name: box
    min: [0.4, 0.0]
    max: [0.6, 0.1]
    reference_point: [0.5, 0.0]
measurements:
  gauges:
    - {name: left, x: 0.2}
    - {name: right, x: 0.8}
  pressure_probes:
    - {name: z10, point: [0.2, 0.10]}
    - {name: z25, point: [0.2, 0.25]}
    - {name: z40, point: [0.8, 0.40]}
output:
  sample_every: 0.02
  particles_every: 0.5
  mcap: false
  rerun: false

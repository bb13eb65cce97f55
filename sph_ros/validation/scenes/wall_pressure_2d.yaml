# yaml-language-server: $schema=../../scene/scene.schema.json
name: wall_pressure_2d
description: >
  Pressure on the wall a dam break runs into: the column of Koshizuka & Oka (width L = 0.146 m,
  height 2L) collapses in their tank, 4L = 0.584 m long, and its surge hits the right wall at about
  t = 0.25 s. Pressure probes sit on the wall's face at 0.2 H0 (H0 = 2L) and near the bed, a gauge
  beside the wall reads the water level there. Once the run-up has fallen back the water against the
  wall is quasi-static: the wall pressure is then rho0 g (eta_w - z) under the local level eta_w
  (hydrostatics), with the acoustic noise of the weakly compressible scheme on top.
dimensions: 2
resolution:
  dx: 0.0073
physics:
  alpha: 0.05
time:
  t_end: 0.8
tank:
  min: [0.0, 0.0]
  max: [0.584, 0.45]
  walls: [bottom, left, right]
fluid:
  - min: [0.0, 0.0]
    max: [0.146, 0.292]
measurements:
  gauges:
    - {name: wall, x: 0.57}
  pressure_probes:
    - {name: wall_02H, point: [0.582, 0.0584]}
    - {name: wall_bed, point: [0.582, 0.012]}
output:
  sample_every: 0.005
  particles_every: 0.1

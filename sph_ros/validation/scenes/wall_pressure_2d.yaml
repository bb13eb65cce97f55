# yaml-language-server: $schema=../../scene/scene.schema.json
name: wall_pressure_2d
description: >
  Pressure on the wall a dam break runs into, against Buchner's experiment (2002; Zhou, De Kat &
  Buchner 1999): a water column 1.2 m long and H = 0.6 m high collapses at t = 0 in a tank 3.22 m
  long, its surge hits the far wall at t sqrt(g/H) = 2.45, runs up it and falls back. From
  t sqrt(g/H) = 3.3 until the plunging wave returns (5.3) the water against the wall is quasi-static:
  sensor P1, 0.16 m above the bed on the wall, reads 0.54 rho g H there
  (sph_ros/validation/data/buchner_2002_wall_pressure.csv), and a weakly compressible run adds its
  acoustic noise on top.
dimensions: 2
resolution:
  dx: 0.015             # H / 40
physics:
  alpha: 0.01           # the schema's default: at 0.05 the artificial viscosity (nu = alpha h c0 / 8, 2D) held back
                        # the surge, 2-6 particles deep where it reaches the wall, and the plateau read 30 % low at
                        # H/40 under the modern profile (22 % at 0.01; docs/validation.md)
time:
  t_end: 1.32           # t sqrt(g/H) = 5.34
tank:
  min: [0.0, 0.0]
  max: [3.22, 1.8]
  walls: [bottom, left, right]
fluid:
  - min: [0.0, 0.0]
    max: [1.2, 0.6]
measurements:
  pressure_probes:
    - {name: P1, point: [3.218, 0.16]}
output:
  sample_every: 0.005
  particles_every: 0.1

# yaml-language-server: $schema=../sph_ros/scene/scene.schema.json
name: dam_break_2d
description: >
  2D dam break on a dry bed: a water column of width L = 0.146 m and height 2L (Koshizuka & Oka 1996;
  Martin & Moyce 1952 with n^2 = 2) collapses at t = 0 in a tank 0.8 m long. The surge front is
  compared with sph_ros/validation/data/{koshizuka_oka_1996,martin_moyce_1952}_front.csv.
dimensions: 2
resolution:
  dx: 0.0073            # L / 20
  lattice: cartesian
physics:
  alpha: 0.05           # SPHysics dam-break value
time:
  t_end: 0.6
tank:
  min: [0.0, 0.0]
  max: [0.8, 0.45]
  walls: [bottom, left, right]
fluid:
  - min: [0.0, 0.0]
    max: [0.146, 0.292]
measurements:
  probes:
    - {name: toe, point: [0.3, 0.01]}
output:
  sample_every: 0.01
  particles_every: 0.02

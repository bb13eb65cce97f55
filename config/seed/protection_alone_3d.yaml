# yaml-language-server: $schema=../../sph_ros/scene/scene.schema.json
name: protection_alone_3d
description: >
  Seed case 4, unprotected: the Yeh & Petroff flume and column (yeh_petroff_dry_3d.yaml) with 0.16 m of
  water behind the gate (x < 0.4 m, dry bed). The force and the overturning moment on the column (about
  its foot on its axis, reference_point) are the baseline that protection_dike_3d.yaml and
  protection_columns_3d.yaml are normalised by; config/sweeps/fig21_unprotected.yaml varies the water
  height. dx = 2.25 cm, h/dx = 1.471, alpha = 0.01 as the seed's 3D runs; structures at 1.125 cm.
dimensions: 3
resolution:
  dx: 0.0225
  h_over_dx: 1.471
physics:
  alpha: 0.01
time:
  t_end: 1.2
tank:
  min: [0.0, 0.0, 0.0]
  max: [1.6, 0.61, 0.75]
fluid:
  - min: [0.0, 0.0, 0.0]
    max: [0.4, 0.61, 0.16]
structures:
  - name: column
    min: [0.9, 0.24, 0.0]
    max: [1.02, 0.36, 0.75]
    dx: 0.01125
    reference_point: [0.96, 0.3, 0.0]
measurements:
  gauges:
    - {name: before_column, x: 0.85, y: 0.3}
  probes:
    - {name: before_column, point: [0.85, 0.3, 0.026]}
output:
  sample_every: 0.005
  particles_every: 0.05
  rerun: false

# yaml-language-server: $schema=../../sph_ros/scene/scene.schema.json
name: protection_columns_3d
description: >
  Seed case 4, behind a row of columns: protection_alone_3d.yaml plus four short columns 8 cm high,
  5 cm (streamwise) x 6 cm, centred across the width at a pitch of 0.1525 m (a quarter of the 0.61 m
  width) with 9 cm gaps between them, their downstream faces 0.2 m in front of the column's upstream
  face (x = 0.65 to 0.70 m). The seed gives the height only; the plan size, the number and the pitch
  are our choice (the gaps are wider than the 3D run's dx so water passes through them).
  config/sweeps/fig20_protection.yaml moves the row to the other distances. Force and moment on the
  column.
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
  - name: barrier_1
    min: [0.65, 0.046, 0.0]
    max: [0.70, 0.106, 0.08]
    dx: 0.01125
  - name: barrier_2
    min: [0.65, 0.199, 0.0]
    max: [0.70, 0.259, 0.08]
    dx: 0.01125
  - name: barrier_3
    min: [0.65, 0.351, 0.0]
    max: [0.70, 0.411, 0.08]
    dx: 0.01125
  - name: barrier_4
    min: [0.65, 0.504, 0.0]
    max: [0.70, 0.564, 0.08]
    dx: 0.01125
measurements:
  gauges:
    - {name: before_column, x: 0.85, y: 0.3}
  probes:
    - {name: before_column, point: [0.85, 0.3, 0.026]}
output:
  sample_every: 0.005
  particles_every: 0.05
  rerun: false

# yaml-language-server: $schema=../../sph_ros/scene/scene.schema.json
name: protection_dike_3d
description: >
  Seed case 4, behind a dike: protection_alone_3d.yaml plus a dike 4 cm high and 4 cm thick across the
  whole flume width, its downstream face 0.2 m in front of the column's upstream face (x = 0.66 to
  0.70 m). The seed gives the height only; the thickness is our choice (two structure spacings of
  the seed's 1.125 cm fit in it with room for its hollow core). config/sweeps/fig20_protection.yaml
  moves it (structures[1].min[0] / max[0]) to the other distances. Force and moment on the column.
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
  - name: dike
    min: [0.66, 0.0, 0.0]
    max: [0.70, 0.61, 0.04]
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

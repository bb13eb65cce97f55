# yaml-language-server: $schema=../../sph_ros/scene/scene.schema.json
name: yeh_petroff_wet_3d
description: >
  Seed case 3 (Yeh & Petroff, as simulated by Gomez-Gesteira & Dalrymple 2004): a dam break onto a tall
  square column. Flume 1.6 x 0.61 x 0.75 m; water 0.4 x 0.61 x 0.3 m behind a gate at x = 0.4 m
  (released at t = 0, no gate motion modelled); column 0.12 x 0.12 m with its upstream face 0.5 m from
  the gate (x = 0.9 m) and its side 0.24 m from the nearest wall (y = 0.24 m), as tall as the flume.
  Wet bed: the experiment's 1 cm layer downstream of the gate cannot be resolved at dx = 2.25 cm (a
  block thinner than dx holds no particles), so it is one particle row, a layer dx thick; at the
  seed's dx that is 2.25 cm (at another dx, set fluid[1].max[2] to that dx). yeh_petroff_dry_3d.yaml
  is the dry-bed twin. dx = 2.25 cm, h = 3.31 cm (h/dx = 1.471),
  alpha = 0.01; the column is hollow with 1.125 cm spacing (seed), its h_B = 1.471 x 1.125 cm
  (boundary_h_over_dx left at h_over_dx: keeping h_B = 3.31 cm on the column would need 2.94 and
  would apply to the tank walls too). The velocity probe sits 0.146 m in front of the column face,
  2.6 cm above the bed, on the column's centre line (the LDV point of the experiment, as reported by
  Raad & Bidoae 2005); the force on the column is its boundary pressures times their tributary area.
  Compared with the shipped sph_ros/validation/data/yeh_petroff_{force,velocity}.csv by `sph-ros validate`.
dimensions: 3
resolution:
  dx: 0.0225
  h_over_dx: 1.471
physics:
  alpha: 0.01
time:
  t_end: 1.5
tank:
  min: [0.0, 0.0, 0.0]
  max: [1.6, 0.61, 0.75]
fluid:
  - min: [0.0, 0.0, 0.0]
    max: [0.4, 0.61, 0.3]
  - min: [0.4, 0.0, 0.0]      # the wet bed, one row of particles (see above)
    max: [1.6, 0.61, 0.0225]
structures:
  - name: column
    min: [0.9, 0.24, 0.0]
    max: [1.02, 0.36, 0.75]
    hollow: true
    dx: 0.01125
    reference_point: [0.96, 0.3, 0.0]   # moments about the column's foot, on its axis
measurements:
  probes:
    - {name: ldv, point: [0.754, 0.3, 0.026]}
  gauges:
    - {name: before_column, x: 0.754, y: 0.3}
output:
  sample_every: 0.005
  particles_every: 0.05
  rerun: false

# yaml-language-server: $schema=../../sph_ros/scene/scene.schema.json
name: stab_dry_bed
description: >
  Thin layer on a dry bed: the column of wet_bed.yaml without the bed; its front runs out as a
  sheet one or two particles thick.
dimensions: 2
resolution:
  dx: 0.005
physics:
  alpha: 0.05
time:
  t_end: 0.5
tank:
  min: [0.0, 0.0]
  max: [1.0, 0.3]
fluid:
  - min: [0.0, 0.0]
    max: [0.2, 0.15]
output:
  mcap: false
  rerun: false

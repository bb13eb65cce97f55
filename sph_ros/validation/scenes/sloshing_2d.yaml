# yaml-language-server: $schema=../../scene/scene.schema.json
name: sloshing_2d
description: >
  First sloshing mode of a closed rectangular tank, 1 m long with water 0.5 m deep, released at t = 0
  from a 2 cm step of the surface (0.52 m over the left half, 0.48 m over the right). The step is
  mostly the first mode cos(pi x / L) (its odd modes fall as 1/n, the even ones are absent); the
  gauges at L/6 and 5L/6 sit on the nodes of the third mode. Linear theory: omega^2 = g k tanh(k h),
  k = pi / L, period 1.182 s. Energy (kinetic + potential + internal) and the volume sum m/rho are
  tracked: nothing may create energy, and mass is conserved exactly (so the volume to Mach^2).
dimensions: 2
resolution:
  dx: 0.02
physics:
  alpha: 0.01
  reference_depth: 0.5
time:
  t_end: 4.0
tank:
  min: [0.0, 0.0]
  max: [1.0, 0.8]
fluid:
  - min: [0.0, 0.0]
    max: [0.5, 0.52]
  - min: [0.5, 0.0]
    max: [1.0, 0.48]
measurements:
  gauges:
    - {name: sixth, x: 0.16667}
    - {name: five_sixths, x: 0.83333}
output:
  sample_every: 0.01
  particles_every: 0.5

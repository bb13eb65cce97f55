# yaml-language-server: $schema=../../sph_ros/scene/scene.schema.json
name: green_water_no_deck_2d
description: >
  Seed case 1 without the deck: green_water_deck_2d.yaml with the deck removed, so the incident wave
  at the deck's position is measured undisturbed.
  Everything else as there: flume 17.3 m x 1.08 m (x = -0.3 to 17.0 m, the piston at rest at x = 0),
  0.665 m of water (19 whole rows of dx; why not the seed's 0.65 m: see green_water_deck_2d.yaml),
  a 1:3 sloping wall at the far end from x = 13.76 m, the same piston signal (8 cm then 44 cm
  strokes, T = 1.0 s then 1.5 s, tanh blend), dx = 3.5 cm, h_F = 4.55 cm, boundaries at 0.69 cm
  with h_B = 0.90 cm, alpha = 0.05, XSPH eps = 0.5, c0_factor 10, dt = 4e-4 s, the same gauges and
  the velocity profile at x = 7.98 m.
dimensions: 2
resolution:
  dx: 0.035
  boundary_dx: 0.0069
  boundary_h_over_dx: 1.3
physics:
  alpha: 0.05
  c0_factor: 10.0
time:
  t_end: 12.0
  dt: 0.0004
tank:
  min: [-0.3, 0.0]
  max: [17.0, 1.08]
  walls: [bottom, left, right]
fluid:
  - min: [-0.3, 0.0]
    max: [17.0, 0.665]   # 19 whole rows of dx (see the description)
slopes:
  - {start: [13.76, 0.0], end: [17.0, 1.08]}
wavemakers:
  - name: piston
    x: 0.0
    script:
      kind: segments
      blend: 0.25
      segments:
        - {period: 1.0, stroke: 0.08, cycles: 2}
        - {period: 1.5, stroke: 0.44, cycles: 2.5}
    limits: {stroke: 0.23, velocity: 1.0, acceleration: 10.0}
measurements:
  gauges:
    - {name: g045, x: 4.5}
    - {name: g050, x: 5.0}
    - {name: g055, x: 5.5}
    - {name: g060, x: 6.0}
    - {name: g065, x: 6.5}
    - {name: g070, x: 7.0}
    - {name: g075, x: 7.5}
    - {name: g080, x: 8.0}
    - {name: g085, x: 8.5}
    - {name: g090, x: 9.0}
    - {name: g095, x: 9.5}
    - {name: g100, x: 10.0}
    - {name: g105, x: 10.5}
    - {name: g110, x: 11.0}
    - {name: g115, x: 11.5}
  probes:
    - {name: u_m51, point: [7.98, 0.155]}
    - {name: u_m44, point: [7.98, 0.225]}
    - {name: u_m37, point: [7.98, 0.295]}
    - {name: u_m30, point: [7.98, 0.365]}
    - {name: u_m23, point: [7.98, 0.435]}
    - {name: u_m16, point: [7.98, 0.505]}
    - {name: u_m09, point: [7.98, 0.575]}
    - {name: u_m02, point: [7.98, 0.645]}
    - {name: u_p03, point: [7.98, 0.695]}
    - {name: u_p10, point: [7.98, 0.765]}
guards:
  density_band: [0.2, 2.0]   # the breaking crest throws spray below 0.5 rho0 (as in large_wave_deck_2d.yaml)
output:
  sample_every: 0.02
  particles_every: 0.1
  rerun: false

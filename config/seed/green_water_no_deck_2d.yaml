name: green_water_no_deck_2d
description: >
  Seed case 1 without the deck: green_water_deck_2d.yaml with the deck removed, so the incident wave
  at the deck's position is measured undisturbed.
  Computational flume 17.3 m x 1.08 m (x = -0.3 to 17.0 m, the piston at rest at x = 0, so x is the
  distance from the piston), water 0.65 m deep, a 1:3 sloping wall at the far end from x = 13.76 m
  (our choice of slope: the seed only says the far end slopes; it absorbs what the deck lets through).
  Piston: two cycles of T = 1.0 s then two and a half of T = 1.5 s with the larger stroke, blended by
  tanh (seed eqs. 19-22; blend 0.25 s). The strokes (8 cm, then 20 cm) are our choice: the seed gives
  none; by Biesel's transfer function they make waves of about 9 cm and 25 cm, so the faster T = 1.5 s
  waves catch the T = 1.0 s ones near the deck and the crest clears its 5.25 cm freeboard.
  dx = 3.5 cm, h_F = 4.55 cm (h/dx = 1.3); boundaries at 0.69 cm spacing with h_B = 0.90 cm
  (boundary_dx 0.0069, boundary_h_over_dx 1.3); alpha = 0.05, XSPH eps = 0.5, c0 from
  B = 100 g H rho0 / gamma (c0_factor 10), dt = 4e-4 s fixed. Gauges from 4.5 m to 11.5 m every
  0.5 m; the velocity profile at x = 7.98 m (2 cm seaward of the deck's front edge at 8 m, so the
  probes' kernels do not reach into the deck) from 0.51 m below to 0.10 m above still water.
dimensions: 2
resolution:
  dx: 0.035
  h_over_dx: 1.3
  boundary_dx: 0.0069
  boundary_h_over_dx: 1.3
physics:
  alpha: 0.05
  xsph_eps: 0.5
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
    max: [17.0, 0.65]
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
        - {period: 1.5, stroke: 0.20, cycles: 2.5}
    limits: {stroke: 0.15, velocity: 1.0, acceleration: 10.0}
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
    - {name: u_m51, point: [7.98, 0.14]}
    - {name: u_m44, point: [7.98, 0.21]}
    - {name: u_m37, point: [7.98, 0.28]}
    - {name: u_m30, point: [7.98, 0.35]}
    - {name: u_m23, point: [7.98, 0.42]}
    - {name: u_m16, point: [7.98, 0.49]}
    - {name: u_m09, point: [7.98, 0.56]}
    - {name: u_m02, point: [7.98, 0.63]}
    - {name: u_p03, point: [7.98, 0.68]}
    - {name: u_p10, point: [7.98, 0.75]}
output:
  sample_every: 0.02
  particles_every: 0.1
  rerun: false

# yaml-language-server: $schema=../../sph_ros/scene/scene.schema.json
name: green_water_deck_2d
description: >
  Seed case 1 (Cox & Ortega 2002 set-up): green water on a fixed deck 0.61 m long and 1.15 cm thick,
  its underside 5.25 cm above still water (z = 0.7175 m) and its front edge 8 m from the piston; the
  deck's boundary density is relaxed (seed eq. 18); green_water_no_deck_2d.yaml is the same flume
  without it.
  Computational flume 17.3 m x 1.08 m (x = -0.3 to 17.0 m, the piston at rest at x = 0, so x is the
  distance from the piston), a 1:3 sloping wall at the far end from x = 13.76 m (our choice of slope:
  the seed only says the far end slopes; it absorbs what the deck lets through).
  Water depth 0.665 m, not the seed's 0.65 m: the lattice fills whole rows of dx from the floor, and
  0.65 m is 18.6 rows of 3.5 cm, so a 0.65 m block held 0.63 m of water and put the deck 7.25 cm above
  it; 19 rows (0.665 m, 2 % deeper) with the deck raised by the same 1.5 cm keep the seed's 5.25 cm
  freeboard, which is what decides the green water.
  Piston: two cycles of T = 1.0 s then two and a half of T = 1.5 s with the larger stroke, blended by
  tanh (seed eqs. 19-22; blend 0.25 s). The strokes (8 cm, then 44 cm, amplitude 0.22 m, within the
  0.23 m limit; peak speed 0.92 m/s) are our choice: the seed gives none. At this dx and
  alpha = 0.05 the flume delivers well under Biesel's height: a 20 cm stroke made 16 cm waves at
  4.5 m whose 6 cm crests stayed under the deck; 28 cm made 22 cm waves and 9.4 cm crests at 8 m and
  put a 4 cm slug on the deck's first 0.14 m; 44 cm (Biesel: 0.56 m) makes about 0.27 m at 4.5-5 m,
  which breaks and arrives at 8 m as a 0.21 m wave with a 12 cm crest, 5 cm over the deck's top
  (docs/validation.md). The faster T = 1.5 s waves also catch the T = 1.0 s ones near the deck.
  Density guard widened to 0.2 rho0 for the breaker's spray.
  dx = 3.5 cm, h_F = 4.55 cm (h/dx = 1.3); boundaries at 0.69 cm spacing with h_B = 0.90 cm
  (boundary_dx 0.0069, boundary_h_over_dx 1.3); alpha = 0.05, XSPH eps = 0.5, c0 from
  B = 100 g H rho0 / gamma (c0_factor 10), dt = 4e-4 s fixed. Gauges from 4.5 m to 11.5 m every
  0.5 m (g080 and g085 stand over the deck: they read the green water's surface when it is wet, the
  water under the deck when it is dry); the velocity profile at x = 7.98 m (2 cm seaward of the
  deck's front edge at 8 m, so the probes' kernels do not reach into the deck) from 0.51 m below to
  0.10 m above still water.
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
structures:
  - name: deck
    min: [8.0, 0.7175]
    max: [8.61, 0.729]
    reference_point: [8.0, 0.7175]   # moments about the deck's front lower corner
    density_relaxation: true         # seed eq. 18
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

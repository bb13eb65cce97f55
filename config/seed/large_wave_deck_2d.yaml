# yaml-language-server: $schema=../../sph_ros/scene/scene.schema.json
name: large_wave_deck_2d
description: >
  Seed case 2, a large wave over a deck: a 9 m flume (x = -0.4 to 8.6 m, the piston at rest at x = 0)
  with the deck's front edge 2 m from the piston; one piston stroke of T = 2 s and amplitude
  A = 0.25 m (stroke 0.5 m) ramped in over 0.25 s, which by Biesel's transfer function asks for a
  wave of about 0.34 m in 0.4 m of water: it breaks onto the deck. The seed gives neither the depth
  nor the deck's size or elevation; our choices: 0.4 m of water, a deck 1 m long and 4 cm thick
  with its underside 5 cm above still water (z = 0.45 to 0.49 m; with 0.1 m the green water at
  dx = 4 cm was too thin to time), and a 1:4 beach at the far end.
  `sph-ros validate` measures the front speed over the deck against the dam-break value
  2 sqrt(g H0), H0 the largest water height over the deck's front edge (gauge deck_front), over
  the first half of the deck (10 % to 50 % of its length, before the thin sheet slows), as the
  seed does (it reports 2.99 +/- 0.06 against 2.88 +/- 0.07 m/s). The gauges from 3.1 to 3.5 m
  (0.1-0.5 m behind the deck's leeward edge, more than 2h from it for dx < 3.8 cm, so their kernels
  do not reach the water on the deck) see the jet behind it; `sph-ros sweep config/sweeps/fig9_jet_height.yaml`
  varies the deck's elevation for the jet height against it (the seed's Fig. 9).
dimensions: 2
resolution:
  dx: 0.02
physics:
  alpha: 0.05
time:
  t_end: 4.0
tank:
  min: [-0.4, 0.0]
  max: [8.6, 1.0]
  walls: [bottom, left, right]
fluid:
  - min: [-0.4, 0.0]
    max: [8.6, 0.4]
slopes:
  - {start: [6.6, 0.0], end: [8.6, 0.5]}
structures:
  - name: deck
    min: [2.0, 0.45]
    max: [3.0, 0.49]
    reference_point: [2.0, 0.45]
    density_relaxation: true
wavemakers:
  - name: piston
    x: 0.0
    script: {kind: sine, stroke: 0.5, period: 2.0, ramp: 0.25}
    limits: {stroke: 0.26, velocity: 1.5, acceleration: 20.0}
measurements:
  gauges:
    - {name: incident, x: 1.0}
    - {name: deck_front, x: 2.02}
    - {name: deck_mid, x: 2.5}
    - {name: lee_310, x: 3.1}       # lee_* and behind_deck: the jet behind the deck (sweeps/fig9_jet_height.yaml)
    - {name: lee_320, x: 3.2}
    - {name: behind_deck, x: 3.3}
    - {name: lee_340, x: 3.4}
    - {name: lee_350, x: 3.5}
    - {name: far, x: 4.0}
  probes:
    - {name: deck_front, point: [1.95, 0.45]}
guards:
  density_band: [0.2, 2.0]   # the plunging breaker throws spray whose density falls below 0.5 rho0
                             # (at dx = 3 cm, t = 2.06 s): it is spray, not a blow-up
output:
  sample_every: 0.01
  particles_every: 0.05
  rerun: false

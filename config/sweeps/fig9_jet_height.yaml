name: fig9_jet_height
description: >
  The seed's Fig. 9 trend: the height of the jet behind (leeward of) the deck against the deck's
  elevation, on seed case 2 (config/seed/large_wave_deck_2d.yaml: 0.4 m of water, a deck 1 m long
  and 4 cm thick from x = 2 m, one piston stroke of T = 2 s and A = 0.25 m). elevation = the deck's
  underside above still water (the scene's own is 0.05 m); the deck keeps its 4 cm thickness.
  The jet height is the highest free surface (kernel mass sum, eq. 23) that the gauges 0.1-0.5 m
  behind the deck's leeward edge (x = 3.1-3.5 m) read over the run, measured from the deck's top
  (z = 0.44 m + elevation); the table also has the deck's peak horizontal force. t_end = 4 s: the
  wave passes the deck at 3-3.6 s (3.5 s cut the highest deck's jet while it still rose), and its
  reflection from the beach is back only after about 6 s. Default dx = 2.5 cm
  (0.4 m of water is 16 whole rows, so still water stays at 0.4 m; 1-2 minutes a run on one
  core); `--profile fine` runs 2 cm, where the front speed over this deck came within 4 % of the
  dam-break value (on commit 5669355 that run stopped on its spray guard instead). What it measured,
  and how far two runs of it agree: docs/validation.md.
params: {dx: 0.025}
profiles:
  fine: {dx: 0.02}
t_end: 4.0
set:
  - "resolution.dx={dx}"
measure:
  structure: deck
  moment_axis: y
  smooth: 0.05
  jet: {structure: deck, gauges: [lee_310, lee_320, behind_deck, lee_340, lee_350]}
blocks:
  - scene: ../seed/large_wave_deck_2d.yaml
    axes: {elevation: [0.03, 0.05, 0.08, 0.12]}
    set:
      - "structures[0].min[1]={0.4 + elevation}"
      - "structures[0].max[1]={0.44 + elevation}"
      - "structures[0].reference_point[1]={0.4 + elevation}"

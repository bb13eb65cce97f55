# yaml-language-server: $schema=../../scene/scene.schema.json
name: piston_wave_2d
description: >
  Validation of the wavemaker and the gauges against linear wavemaker theory: a piston (at rest at
  x = 0) in water 0.3 m deep makes small-amplitude waves, stroke S = 3 cm, T = 1.0 s (kh = 1.37,
  H/L = 0.03, so linear theory holds), ramped in with tanh over 1 s; a 1:3.3 beach from x = 3.0 m
  absorbs them. Biesel's transfer function H/S = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh) gives
  H = 3.9 cm. The gauges at 0.9, 1.2 and 1.5 m are past the evanescent near field (about 2 depths)
  and, over 3.5 s < t < 6 s, see the fully ramped waves before the beach's reflection returns. The
  wave is only about 2 dx high at dx = 2 cm: this case measures what a coarse run makes of it.
dimensions: 2
resolution:
  dx: 0.02
physics:
  alpha: 0.01          # the seed's 3D value: at 0.05 the artificial viscosity (nu ~ alpha h c0 / 8)
time:
  t_end: 6.0
tank:
  min: [-0.3, 0.0]
  max: [4.5, 0.6]
  walls: [bottom, left, right]
fluid:
  - min: [-0.3, 0.0]
    max: [4.5, 0.3]
slopes:
  - {start: [3.0, 0.0], end: [4.5, 0.45]}
wavemakers:
  - name: piston
    x: 0.0
    script: {kind: sine, stroke: 0.03, period: 1.0, ramp: 1.0}
    limits: {stroke: 0.1, velocity: 0.5, acceleration: 10.0}
measurements:
  gauges:
    - {name: g090, x: 0.9}
    - {name: g120, x: 1.2}
    - {name: g150, x: 1.5}
output:
  sample_every: 0.02
  particles_every: 0.5
  mcap: false
  rerun: false

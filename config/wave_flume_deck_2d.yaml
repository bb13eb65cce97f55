# yaml-language-server: $schema=../sph_ros/scene/scene.schema.json
name: wave_flume_deck_2d
description: >
  The product's point in one scene: a piston wavemaker makes regular waves in a 2D flume 0.4 m deep;
  they run up to a fixed deck whose underside is 5 cm above still water and break over it, then
  die on a beach. The deck's wrench, gauges before and after it, and a velocity probe are published.
  Piston: 0.12 m stroke, T = 1.2 s, ramped in with tanh over 1 s; linear wavemaker theory gives
  waves of about 0.14 m, so crests reach the deck. The modern scheme profile (Wendland C2, delta-SPH,
  symplectic: docs/validation.md) reaches every error threshold of the validation first.
dimensions: 2
resolution:
  dx: 0.025
physics:
  profile: modern
  alpha: 0.05
time:
  t_end: 10.0
tank:
  min: [0.0, 0.0]
  max: [6.0, 0.8]
fluid:
  - min: [0.0, 0.0]
    max: [6.0, 0.4]
slopes:
  - {start: [4.9, 0.0], end: [6.0, 0.55]}
structures:
  - name: deck
    min: [3.9, 0.45]
    max: [4.5, 0.5]        # two boundary rows: each face its own (a one-row deck reads no vertical load)
    reference_point: [3.9, 0.45]
wavemakers:
  - name: piston
    x: 0.3
    script: {kind: sine, stroke: 0.12, period: 1.2, ramp: 1.0}
    limits: {stroke: 0.2, velocity: 1.0, acceleration: 10.0}
    command: {timeout: 1.0, fallback: script}
measurements:
  gauges:
    - {name: g1, x: 1.5}
    - {name: g2, x: 3.0}
    - {name: g3, x: 3.8}
    - {name: g4, x: 4.7}
  probes:
    - {name: deck_front, point: [3.8, 0.35]}
  pressure_probes:
    - {name: bed_g2, point: [3.0, 0.07]}
output:
  sample_every: 0.02
  particles_every: 0.05

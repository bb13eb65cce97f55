name: fig21_unprotected
description: >
  The seed's Fig. 21: peak force and overturning moment on the unprotected column against the height
  of the water behind the gate (the wave height). Default params: dx = 3 cm (structures at dx/2);
  `--profile seed` runs the seed's dx = 2.25 cm with the column at 1.125 cm.
params: {dx: 0.03}
profiles:
  seed: {dx: 0.0225}
t_end: 1.0
set:
  - "resolution.dx={dx}"
  - "structures[0].dx={dx / 2}"
measure: {structure: column, moment_axis: y, smooth: 0.05}
blocks:
  - scene: ../seed/protection_alone_3d.yaml
    axes: {height: [0.10, 0.13, 0.16, 0.20, 0.25, 0.30]}
    set:
      - "fluid[0].max[2]={height}"

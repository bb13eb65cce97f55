name: fig20_protection
description: >
  The seed's Fig. 20: force and overturning moment on the column behind a dike (4 cm high) and behind
  a row of short columns (8 cm high) at several distances, normalised by the unprotected column
  (0.16 m of water behind the gate). distance = from the barrier's downstream face to the column's
  upstream face (x = 0.9 m). Default params: dx = 3 cm (structures at dx/2), which finishes on a
  2-core machine (1-3 minutes a run); at 4 cm the 0.16 m of water is 4 particles deep and the
  barriers stop nearly all of it. `--profile seed` runs the seed's dx = 2.25 cm with structures at
  1.125 cm.
params: {dx: 0.03}
profiles:
  seed: {dx: 0.0225}
t_end: 1.0
set:
  - "resolution.dx={dx}"
  - "structures[0].dx={dx / 2}"
measure: {structure: column, moment_axis: y, smooth: 0.05}
normalise_by: {barrier: alone}
blocks:
  - scene: ../seed/protection_alone_3d.yaml
    params: {barrier: alone}
  - scene: ../seed/protection_dike_3d.yaml
    params: {barrier: dike}
    axes: {distance: [0.1, 0.2, 0.3]}
    set:
      - "structures[1].dx={dx / 2}"
      - "structures[1].min[0]={0.9 - distance - 0.04}"
      - "structures[1].max[0]={0.9 - distance}"
  - scene: ../seed/protection_columns_3d.yaml
    params: {barrier: columns}
    axes: {distance: [0.1, 0.2, 0.3]}
    set:
      - "structures[1].dx={dx / 2}"
      - "structures[2].dx={dx / 2}"
      - "structures[3].dx={dx / 2}"
      - "structures[4].dx={dx / 2}"
      - "structures[1].min[0]={0.9 - distance - 0.05}"
      - "structures[1].max[0]={0.9 - distance}"
      - "structures[2].min[0]={0.9 - distance - 0.05}"
      - "structures[2].max[0]={0.9 - distance}"
      - "structures[3].min[0]={0.9 - distance - 0.05}"
      - "structures[3].max[0]={0.9 - distance}"
      - "structures[4].min[0]={0.9 - distance - 0.05}"
      - "structures[4].max[0]={0.9 - distance}"

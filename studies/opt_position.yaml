kind: optimise
title: "Optimisation 2: shockloop position (Fig. 14)"
reproduces: Fig. 14 and the optimisation-2 text (minimum 0.1934 J at rx5 = 0.00413 m)
description: >
  The paper's second fmincon run: x and y positions of the fifth spring (the shockloop) within
  +-0.01 m, rz held, Kzz = 18700 N/m on all five springs, the paper's energy convention at
  361 rad/s. Verified by a 201 x 201 grid, 8 multistarts and scipy SLSQP.
pump: pumps/opt_position.yaml
objective: paper_total_J
variables:
  - {target: shockloop, parameter: rx, lower: -0.01, upper: 0.01}
  - {target: shockloop, parameter: ry, lower: -0.01, upper: 0.01}
verification: {grid_per_axis: 201, multistart: 8, scipy: true}
curves:
  - {variable: shockloop.rx, points: 401}
  - {variable: shockloop.ry, points: 401}
paper: opt2
sensitivity: true

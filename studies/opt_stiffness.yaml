kind: optimise
title: "Optimisation 1: spring rigidities (Fig. 13)"
reproduces: Fig. 13 and the optimisation-1 text (minimum 0.245 J at Kzz = 18700 N/m)
description: >
  The paper's first fmincon run, with IPOPT on the symbolic model: the five rigidities
  (Kxx, Kyy, Kzz, Ktheta_x, Ktheta_y) of the four helical springs within the paper's bounds,
  shockloop fixed (FINDINGS.md s.6), the paper's energy convention at 361 rad/s. Verified by a
  21^3 grid over the three rigidities with an effect, 8 multistarts and scipy SLSQP.
pump: pumps/baseline.yaml
objective: paper_total_J
variables:
  - {target: suspension, parameter: kxx, lower: 10000, upper: 50000}
  - {target: suspension, parameter: kyy, lower: 10000, upper: 50000}
  - {target: suspension, parameter: kzz, lower: 3700, upper: 18700}
  - {target: suspension, parameter: ktx, lower: 0.5, upper: 5.0}
  - {target: suspension, parameter: kty, lower: 0.5, upper: 5.0}
verification: {grid_per_axis: 21, multistart: 8, scipy: true}
curves:
  - {variable: suspension.kzz, points: 301}
paper: opt1
sensitivity: true

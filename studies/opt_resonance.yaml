kind: optimise
title: "Beyond the paper: stiffening with resonance avoidance"
description: >
  The paper's objective pushes Kzz to whatever upper bound it is given. With the bound on
  Kzz widened to 200000 N/m, how far can one stiffen before a natural frequency enters the
  operating band 2800-3600 rpm (293.2-377.0 rad/s) with a 10 % margin? The constraint is
  smooth and eigenvalue-free (c M - K positive definite through a Cholesky factor with slack,
  scaled by the mass diagonal) and checked afterwards by a full eigen-analysis.
pump: pumps/baseline.yaml
objective: paper_total_J
variables:
  - {target: suspension, parameter: kxx, lower: 10000, upper: 50000}
  - {target: suspension, parameter: kyy, lower: 10000, upper: 50000}
  - {target: suspension, parameter: kzz, lower: 3700, upper: 200000}
  - {target: suspension, parameter: ktx, lower: 0.5, upper: 5.0}
  - {target: suspension, parameter: kty, lower: 0.5, upper: 5.0}
constraints:
  resonance: {band_rad_s: [293.2153, 376.9911], margin: 0.1, side: below}
verification: {grid_per_axis: 21, multistart: 8, scipy: true}
curves:
  - {variable: suspension.kzz, points: 201}

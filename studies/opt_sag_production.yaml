kind: optimise
title: "Beyond the paper: the sag limit held for 99 % of produced pumps, not only the nominal one"
description: >
  As studies/opt_sag.yaml (worst transmitted force over 2800-3600 rpm, 293.2-377.0 rad/s, 21
  speeds; helical springs 1-4 with Kxx = Kyy = (E/G) Kzz tied; Kzz, Ktheta_x, Ktheta_y free),
  but the 2 mm static sag limit must hold for 99 % of the pumps produced under the scatter of
  studies/opt_robust.yaml (spring rigidities 5 %, positions 0.5 mm, mass 1 %, pitch inertia
  3 %, normal): a chance constraint, by a CVaR bound on a sample-average approximation over
  256 scrambled-Sobol pumps in the NLP, checked by an independent Monte Carlo of 100000 pumps.
  The grid, multistart and scipy checks do not know the chance constraint and are off; the KKT
  check and the Monte Carlo prove the optimum.
pump: pumps/baseline.yaml
objective: transmitted_force_N
speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 21}
measure: worst
variables:
  - {target: suspension, parameter: kzz, lower: 3700, upper: 18700, tie: {kxx: 2.6087, kyy: 2.6087}}
  - {target: suspension, parameter: ktx, lower: 0.5, upper: 5.0}
  - {target: suspension, parameter: kty, lower: 0.5, upper: 5.0}
constraints:
  max_sag_m:
    limit: 2 mm
    probability: 0.99
    scatter:
      - {target: suspension, parameter: kxx, distribution: normal, relative_sd: 0.05}
      - {target: suspension, parameter: kyy, distribution: normal, relative_sd: 0.05}
      - {target: suspension, parameter: kzz, distribution: normal, relative_sd: 0.05}
      - {target: shockloop, parameter: kxx, distribution: normal, relative_sd: 0.05}
      - {target: shockloop, parameter: kyy, distribution: normal, relative_sd: 0.05}
      - {target: shockloop, parameter: kzz, distribution: normal, relative_sd: 0.05}
      - {target: suspension, parameter: rx, distribution: normal, sd: 0.0005, per_spring: false}
      - {target: suspension, parameter: ry, distribution: normal, sd: 0.0005, per_spring: false}
      - {target: suspension, parameter: rz, distribution: normal, sd: 0.0005, per_spring: false}
      - {target: shockloop, parameter: rx, distribution: normal, sd: 0.0005}
      - {target: shockloop, parameter: rz, distribution: normal, sd: 0.0005}
      - {parameter: mass.m, distribution: normal, relative_sd: 0.01}
      - {parameter: mass.Iyy, distribution: normal, relative_sd: 0.03}
    samples: 256
    seed: 1
    check: {samples: 100000, seed: 20261218}
verification: {grid_per_axis: 0, multistart: 0, scipy: false}

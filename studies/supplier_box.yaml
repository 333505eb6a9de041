kind: solution_space
title: "Beyond the paper: the tolerance box a spring supplier can be given (force and sag requirements)"
description: >
  Around the design Kzz = 6000 N/m (Kxx = Kyy = (E/G) Kzz tied, helical springs 1-4) and
  Ktheta_y = 1.0 N m/rad: the largest box of Kzz and Ktheta_y (within the paper's bounds
  3700-18700 N/m and 0.5-5 N m/rad) in which the worst transmitted force over 2800-3600 rpm
  stays at most 12 N and the static sag at most 2 mm, every point of the box included. The
  band is sampled at 5 speeds (its ends included) to keep the 10^5-point Monte Carlo fast.
pump: pumps/baseline.yaml
design: {suspension.kzz: 6000, suspension.kty: 1.0}
variables:
  - {target: suspension, parameter: kzz, lower: 3700, upper: 18700, tie: {kxx: 2.6087, kyy: 2.6087}}
  - {target: suspension, parameter: kty, lower: 0.5, upper: 5.0}
requirements:
  transmitted_force_N: {measure: worst, max: 12.0}
  max_sag_m: 0.002
speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 5}
verification: {samples: 100000, seed: 0}

kind: optimise
title: "Beyond the paper: softest mount under a static sag limit"
description: >
  A physical objective (worst transmitted force over the operating band 2800-3600 rpm,
  21 speeds, epigraph form) wants soft springs; the pump must not sag onto its stops. Static
  z sag under gravity at most 2.0 mm (baseline 1.61 mm; all springs at the lower bounds would
  sag 2.7 mm). Variables and bounds as in the paper's optimisation 1.
pump: pumps/baseline.yaml
objective: transmitted_force_N
speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 21}
measure: worst
variables:
  - {target: suspension, parameter: kxx, lower: 10000, upper: 50000}
  - {target: suspension, parameter: kyy, lower: 10000, upper: 50000}
  - {target: suspension, parameter: kzz, lower: 3700, upper: 18700}
  - {target: suspension, parameter: ktx, lower: 0.5, upper: 5.0}
  - {target: suspension, parameter: kty, lower: 0.5, upper: 5.0}
constraints:
  max_sag_m: 0.002
verification: {grid_per_axis: 21, multistart: 8, scipy: true}
curves:
  - {variable: suspension.kzz, points: 201}

kind: optimise
title: "Beyond the paper: the band-worst transmitted force optimised with the gas torque in"
description: >
  The design question of opt_stiffness_physical asked again of the pump driven by the gas torque of
  the shipped R600a LBP cycle beside the slider crank (pumps/gas_baseline.yaml, harmonics 1-10):
  the rigidities of springs 1-4 (same variables and bounds) chosen for the worst force transmitted
  to the housing over the operating band 2800-3600 rpm (293.2-377.0 rad/s, 11 speeds, epigraph
  variable). Does Kxx stay the lever (levers.csv: one-at-a-time changes judged by the band-worst
  force), and what does the recommended design become? Verified by the KKT conditions, a grid
  (3 per axis) and a multistart.
pump: pumps/gas_baseline.yaml
objective: transmitted_force_N
speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 11}
measure: worst
variables:
  - {target: suspension, parameter: kxx, lower: 10000, upper: 50000}
  - {target: suspension, parameter: kyy, lower: 10000, upper: 50000}
  - {target: suspension, parameter: kzz, lower: 3700, upper: 18700}
  - {target: suspension, parameter: ktx, lower: 0.5, upper: 5.0}
  - {target: suspension, parameter: kty, lower: 0.5, upper: 5.0}
verification: {grid_per_axis: 3, multistart: 1, scipy: false}
levers:
  - {target: suspension, parameter: kxx, value: 10000}
  - {target: suspension, parameter: kyy, value: 10000}
  - {target: suspension, parameter: kzz, value: 3700}
  - {target: suspension, parameter: kzz, value: 18700}
  - {target: suspension, parameter: ktx, value: 0.5}
  - {target: suspension, parameter: kty, value: 0.5}
  - {target: suspension, parameter: kty, value: 5.0}

kind: optimise
title: "Beyond the paper: helical springs softened for transmitted force, under a static sag limit"
description: >
  Helical springs 1-4 (Kxx = Kyy = (E/G) Kzz tied, FINDINGS.md s.1: E/G = 206842/79290 for the
  Table 1 steel): one wire geometry sets all three, so the piston-axis rigidity Kxx -- the real
  lever on the force transmitted to the housing -- can only be softened by softening Kzz, which
  lets the pump sag. Objective: worst transmitted force over the operating band 2800-3600 rpm
  (293.2-377.0 rad/s, 21 speeds, epigraph form); static z sag under gravity at most 2.0 mm
  (baseline 1.61 mm). Free: Kzz of springs 1-4 within the paper's bounds (3700-18700 N/m, so
  Kxx = Kyy within 9652-48783 N/m) and Ktheta_x, Ktheta_y within 0.5-5 N m/rad. One-at-a-time
  levers show which rigidity moves the force.
pump: pumps/baseline.yaml
objective: transmitted_force_N
speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 21}
measure: worst
variables:
  - {target: suspension, parameter: kzz, lower: 3700, upper: 18700, tie: {kxx: 2.6087, kyy: 2.6087}}
  - {target: suspension, parameter: ktx, lower: 0.5, upper: 5.0}
  - {target: suspension, parameter: kty, lower: 0.5, upper: 5.0}
constraints:
  max_sag_m: 0.002
verification: {grid_per_axis: 41, multistart: 8, scipy: true}
curves:
  - {variable: suspension.kzz, points: 201}
  - {variable: suspension.kty, points: 201}
levers:
  - {target: suspension, parameter: kxx, value: 10000}
  - {target: suspension, parameter: kyy, value: 10000}
  - {target: suspension, parameter: kzz, value: 3700}
  - {target: suspension, parameter: kzz, value: 18700}
  - {target: suspension, parameter: kty, value: 0.5}
  - {target: suspension, parameter: kty, value: 5.0}

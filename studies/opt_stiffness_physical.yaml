kind: optimise
title: "Beyond the paper: optimisation of the stiffness under physical objectives"
description: >
  Does the paper's recommendation (stiffen Kzz of springs 1-4 to its upper bound) survive a physical objective? The reference solve is
  the paper's own (paper energy convention at 361 rad/s); the same variables and bounds are
  then optimised for the cycle-mean energy of the dynamic response and for the force
  transmitted to the housing, at 361 rad/s and over the operating band 2800-3600 rpm
  (293.2-377.0 rad/s, 21 speeds; worst case by an epigraph variable, and band mean). Each
  alternative is verified by its own grid (11 per axis), 4 multistarts and scipy SLSQP.
pump: pumps/baseline.yaml
objective: paper_total_J
variables:
  - {target: suspension, parameter: kxx, lower: 10000, upper: 50000}
  - {target: suspension, parameter: kyy, lower: 10000, upper: 50000}
  - {target: suspension, parameter: kzz, lower: 3700, upper: 18700}
  - {target: suspension, parameter: ktx, lower: 0.5, upper: 5.0}
  - {target: suspension, parameter: kty, lower: 0.5, upper: 5.0}
verification: {grid_per_axis: 11, multistart: 4, scipy: true}
curves:
  - {variable: suspension.kzz, points: 201}
compare:
  - {name: "cycle-mean energy at 361 rad/s", objective: cycle_mean_total_J, speed: 361.0}
  - {name: "transmitted force at 361 rad/s", objective: transmitted_force_N, speed: 361.0}
  - {name: "cycle-mean energy, band worst", objective: cycle_mean_total_J, speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 21}, measure: worst}
  - {name: "cycle-mean energy, band mean", objective: cycle_mean_total_J, speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 21}, measure: mean}
  - {name: "transmitted force, band worst", objective: transmitted_force_N, speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 21}, measure: worst}
  - {name: "transmitted force, band mean", objective: transmitted_force_N, speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 21}, measure: mean}
paper_design:
  - {variable: suspension.kzz, value: 18700}
levers:
  - {target: suspension, parameter: kxx, value: 10000}
  - {target: suspension, parameter: kyy, value: 10000}
  - {target: suspension, parameter: kzz, value: 3700}
  - {target: suspension, parameter: kzz, value: 18700}
  - {target: suspension, parameter: ktx, value: 0.5}
  - {target: suspension, parameter: kty, value: 0.5}
  - {target: suspension, parameter: kty, value: 5.0}

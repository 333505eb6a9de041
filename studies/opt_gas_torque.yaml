kind: optimise
title: "Beyond the paper: the band-worst transmitted force optimised with the gas torque in"
description: >
  The design question of opt_stiffness_physical asked again of the pump driven by the gas torque of
  the shipped R600a LBP cycle beside the slider crank (pumps/gas_baseline.yaml, harmonics 1-10):
  the rigidities of springs 1-4 (same variables and bounds) chosen for the worst force transmitted
  to the housing over the operating band 2800-3600 rpm (293.2-377.0 rad/s, 21 speeds, epigraph
  variable). Does Kxx stay the lever (levers.csv), and what does the recommended design become?
  Compared: the band-mean force, the band-worst cycle-mean energy and the band-worst transmitted
  moment (the gas torque's own path). Verified by a grid (5 per axis), 2 multistarts and scipy SLSQP.
pump: pumps/gas_baseline.yaml
objective: transmitted_force_N
speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 21}
measure: worst
variables:
  - {target: suspension, parameter: kxx, lower: 10000, upper: 50000}
  - {target: suspension, parameter: kyy, lower: 10000, upper: 50000}
  - {target: suspension, parameter: kzz, lower: 3700, upper: 18700}
  - {target: suspension, parameter: ktx, lower: 0.5, upper: 5.0}
  - {target: suspension, parameter: kty, lower: 0.5, upper: 5.0}
verification: {grid_per_axis: 5, multistart: 2, scipy: true}
compare:
  - {name: "transmitted force, band mean", objective: transmitted_force_N, speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 21}, measure: mean}
  - {name: "cycle-mean energy, band worst", objective: cycle_mean_total_J, speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 21}, measure: worst}
  - {name: "transmitted moment, band worst", objective: transmitted_moment_Nm, speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 21}, measure: worst}
levers:
  - {target: suspension, parameter: kxx, value: 10000}
  - {target: suspension, parameter: kyy, value: 10000}
  - {target: suspension, parameter: kzz, value: 3700}
  - {target: suspension, parameter: kzz, value: 18700}
  - {target: suspension, parameter: ktx, value: 0.5}
  - {target: suspension, parameter: kty, value: 0.5}
  - {target: suspension, parameter: kty, value: 5.0}

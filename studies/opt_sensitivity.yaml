kind: optimise
title: "Beyond the paper: sensitivity of the optimal objective to the pump data"
description: >
  How much does the optimal objective value of the paper's final design problem (optimisation 2:
  shockloop x, y within +-0.01 m, Kzz = 18700 N/m on all springs) change when the mass, inertia
  and excitation data change (the design re-optimised; the shift of the optimal design itself
  is not reported)? Derivatives of the optimal objective by the envelope theorem
  (CasADi AD of the Lagrangian with IPOPT's multipliers), each checked by a central
  finite-difference re-solve. Objective: the band-worst transmitted force (2800-3600 rpm, 21
  speeds), the physical counterpart of the paper's energy (whose sensitivity table is in
  results/opt_position/sensitivity.csv). Elasticity = percent change of the optimal objective
  per +1 % of the datum.
pump: pumps/opt_position.yaml
objective: transmitted_force_N
speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 21}
measure: worst
variables:
  - {target: shockloop, parameter: rx, lower: -0.01, upper: 0.01}
  - {target: shockloop, parameter: ry, lower: -0.01, upper: 0.01}
verification: {grid_per_axis: 41, multistart: 4, scipy: true}
sensitivity: true

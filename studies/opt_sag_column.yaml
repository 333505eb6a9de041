kind: spring_design
title: "Beyond the paper: opt_sag re-examined under the column model"
description: >
  opt_sag softens Kzz of springs 1-4 with Kxx = Kyy = (E/G) Kzz tied (the paper's equivalent-rod
  rule: one wire geometry). Here the same question under model column: the plausible spring of
  the paper's axial rigidity (pumps/baseline_column.yaml; ASSUMPTIONS there: r = 7 mm, n = 6,
  d = 1.8781 mm, L0 = 35 mm, both ends fixed) with only its wire diameter free (so kzz spans the
  opt_sag range 3700-18700 N/m, kzz ~ d^4), its lateral and tilt rigidities following from the
  coil as a column at its installed height. Worst transmitted force over 2800-3600 rpm, static
  sag at most 2 mm, no other limit (as opt_sag). Reference: the opt_sag optimum in the paper model.
pump: pumps/baseline_column.yaml
objective: transmitted_force_N
speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 21}
variables:
  - {target: suspension, parameter: wire_diameter, lower: 0.0015745, upper: 0.0023608}
constraints:
  max_sag_m: 0.002
reference: {name: opt_sag, target: suspension, rigidity: {kxx: 14829, kyy: 14829, kzz: 5684.5, ktx: 1.1551, kty: 0.5, ktz: 0}}

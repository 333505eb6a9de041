kind: spring_design
title: "Beyond the paper: springs 1-4 designed by wire, coil radius and coil count (column model)"
description: >
  Springs 1-4 as real helical coils (pumps/baseline_column.yaml: music wire, both ends fixed,
  free length 35 mm, Haringx column model at the installed height) designed by wire diameter,
  mean coil radius and active coil count (continuous; the integer neighbours are re-solved) for
  the worst transmitted force over 2800-3600 rpm (21 speeds), under the spring index 4..12, the
  Wahl-corrected stress (0.45 Rm), Goodman fatigue, surge (10 % above the highest excitation
  harmonic), buckling and solid-height limits and the 2 mm static sag limit. Reference: today's
  opt_sag design (Kzz = 5684.5 N/m, Kxx = Kyy = 2.6087 Kzz by the paper's rule, Kty = 0.5 N m/rad).
  Then the spring you can order: wire from the ISO 3 R20 series, active coils in half steps
  (branch and bound on the IPOPT relaxations, discrete.csv), and the cost of rounding.
pump: pumps/baseline_column.yaml
objective: transmitted_force_N
speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 21}
variables:
  - {target: suspension, parameter: wire_diameter, lower: 0.0012, upper: 0.003}
  - {target: suspension, parameter: mean_radius, lower: 0.004, upper: 0.012}
  - {target: suspension, parameter: active_coils, lower: 3, upper: 15}
constraints:
  max_sag_m: 0.002
  spring_design: {index: [4, 12], stress: true, fatigue: true, surge_margin: 0.1, buckling: true, solid: true}
wire_series: ISO3-R20
coil_step: 0.5
reference: {name: opt_sag, target: suspension, rigidity: {kxx: 14829, kyy: 14829, kzz: 5684.5, ktx: 1.1551, kty: 0.5, ktz: 0}}

kind: optimise
title: "Beyond the paper: the transmitted-force design of the band made robust to manufacturing scatter"
description: >
  The design of studies/opt_sag.yaml (helical springs 1-4 with Kxx = Kyy = (E/G) Kzz tied,
  Ktheta_x and Ktheta_y free, static sag at most 2.0 mm) made robust to the scatter of
  studies/tolerance_baseline.yaml: every spring's translational rigidities +-5 % (normal,
  relative sd 0.05, per spring; multiplicative on the design value where the rigidity is a
  design variable), spring positions 0.5 mm (normal), mass 1 % and pitch inertia 3 %. The
  objective is mean + 3 sd of the band-mean transmitted force over the 2800-3600 rpm band
  (11 speeds, fewer than opt_sag's 21 to keep the run short; band mean because mean + k sd is
  not monotone in the samples, so it takes no per-sample epigraph), as a sample-average
  approximation over 64 scrambled-Sobol samples in one IPOPT NLP (exact gradients, limited-memory
  Hessian). The
  robust and the nominal optimum are then compared under an independent Monte Carlo of
  131072 samples (another seed).
pump: pumps/baseline.yaml
objective:
  quantity: transmitted_force_N
  robust:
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
    samples: 64
    seed: 1
    measure: mean_plus_k_sd
    k: 3
    check: {samples: 131072, seed: 20261215}
speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 11}
measure: mean
variables:
  - {target: suspension, parameter: kzz, lower: 3700, upper: 18700, tie: {kxx: 2.6087, kyy: 2.6087}}
  - {target: suspension, parameter: ktx, lower: 0.5, upper: 5.0}
  - {target: suspension, parameter: kty, lower: 0.5, upper: 5.0}
constraints:
  max_sag_m: 0.002
verification: {grid_per_axis: 7, multistart: 4, scipy: false}

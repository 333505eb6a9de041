kind: tolerance
title: Baseline pump under spring and mass scatter
description: >
  Beyond the paper. The baseline pump with every spring's three translational rigidities
  scattered +-5 % (normal, relative sd 0.05, each spring independently), every spring position
  scattered by 0.5 mm (normal, sd 0.0005 m per coordinate), the mass by 1 % and the pitch
  inertia Iyy by 3 % (normal), over the 2800-3600 rpm inverter band: spread of every natural
  frequency, resonance risk, transmitted-force percentiles and the Sobol ranking of the
  tolerances (Saltelli design, base N 1024).
pump: pumps/baseline.yaml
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
samples: 1024
sampler: sobol
seed: 20261214
sobol_indices: true
speeds: {start_rad_s: 293.2, stop_rad_s: 377.0, count: 41}
margin: 0.10

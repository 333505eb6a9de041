kind: sweep
title: Frequency sweep of the Table 2 conditions
reproduces: Figs. 10, 11 and 12
description: >
  The sweep of sweep_baseline for condition 1, the baseline and condition 2 of Table 2, which
  change the rigidities of springs 1-4 only (the shockloop keeps the baseline's; FINDINGS.md
  s.4).
pump: pumps/baseline.yaml
speeds: {start_rad_s: 0.0, stop_rad_s: 471.24, count: 2001}
variants:
  - {name: condition1, target: suspension, rigidity: {kxx: 10000, kyy: 10000, kzz: 3700}}
  - {name: baseline}
  - {name: condition2, target: suspension, rigidity: {kxx: 50000, kyy: 50000, kzz: 18000}}
paper_figures: {x_amplitude: Fig. 10, thy_amplitude: Fig. 11, energy_paper: Fig. 12,
                energy_cycle_mean: none, transmitted_force: none}

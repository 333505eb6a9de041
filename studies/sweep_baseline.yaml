kind: sweep
title: Baseline frequency sweep
reproduces: Figs. 7, 8 and 9
description: >
  First-harmonic x and theta_y amplitudes, energies (paper and cycle-mean conventions) and the
  force transmitted to the housing of the baseline pump from 0 to 4500 rpm (471.24 rad/s),
  undamped as in the paper, with the grid refined around every resonance.
pump: pumps/baseline.yaml
speeds: {start_rad_s: 0.0, stop_rad_s: 471.24, count: 2001}
variants:
  - {name: baseline}
paper_figures: {x_amplitude: Fig. 7, thy_amplitude: Fig. 8, energy_paper: Fig. 9,
                energy_cycle_mean: none, transmitted_force: none}

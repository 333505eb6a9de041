kind: time_history
title: Baseline time history from rest
reproduces: Figs. 5 and 6
description: >
  Undamped response of the baseline pump from rest to the gravity step plus the piston force
  at 361 rad/s (crank at top dead centre at t = 0), integrated with CVODES and checked against
  the exact modal-superposition solution.
pump: pumps/baseline.yaml
window: {t_end_s: 0.5, samples: 5001}

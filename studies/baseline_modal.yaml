kind: modal
title: Baseline modal analysis
reproduces: printed K, Table 2 baseline frequencies, Eqs. 15-16
description: >
  Total stiffness matrix, natural frequencies and mode shapes of the baseline pump, against
  the paper's printed K, the six baseline frequencies and the coefficients of Eqs. 15-16.
pump: pumps/baseline.yaml

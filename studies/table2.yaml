kind: parametric
title: Spring stiffness variation (Table 2)
reproduces: Table 2
description: >
  Kinetic and potential energy (paper convention) and the six natural frequencies for
  condition 1, the baseline and condition 2, which change the rigidities of springs 1-4 only
  (FINDINGS.md s.4); frequencies labelled f1..f6 by mass-weighted MAC tracking from the
  baseline. Beside them the cycle-mean energies and the transmitted force.
pump: pumps/baseline.yaml
variants:
  - {name: condition1, target: suspension, rigidity: {kxx: 10000, kyy: 10000, kzz: 3700}}
  - {name: baseline}
  - {name: condition2, target: suspension, rigidity: {kxx: 50000, kyy: 50000, kzz: 18000}}

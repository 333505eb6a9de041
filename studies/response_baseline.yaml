kind: response
title: Baseline steady-state response at 361 rad/s
reproduces: baseline KE and PE (Results text, Table 2)
description: >
  Static gravity sag, first-harmonic amplitudes, energies under the paper's convention and the
  physical cycle-mean convention, and the force transmitted to the housing, for the baseline
  pump at its running speed of 361 rad/s (undamped, as in the paper).
pump: pumps/baseline.yaml

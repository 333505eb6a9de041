kind: response
title: "Beyond the paper: the gas torque of an R600a LBP cycle beside the slider-crank force, at 361 rad/s"
description: >
  The baseline at its running speed driven by the slider crank (harmonics 1 and 2) and by the
  gas torque of the shipped R600a cycle at the ASHRAE LBP point (pumps/gas_baseline.yaml,
  pumps/gas/r600a_lbp.csv): the cylinder pressure leaves the torque T_g = -(p - p_shell) A dx_p/dtheta
  on the crank, and with a constant-torque motor the body feels its fluctuation, a moment about the
  shaft (z) in ten harmonics with their phases. Amplitudes, energies and transmitted force and moment
  per harmonic; summary gas_torque and the figure gas_torque.png. Compare response_baseline.
pump: pumps/gas_baseline.yaml

kind: sweep
title: "Beyond the paper: frequency sweep with the gas torque and the slider-crank force together"
description: >
  The baseline swept from 1 to 471.24 rad/s (4500 rpm) driven by the slider crank (harmonics 1
  and 2) and the gas torque of the shipped R600a LBP cycle (pumps/gas_baseline.yaml: ten harmonics
  of the body moment about the shaft z, with their phases, constant-torque motor). The moment
  harmonics are the operating point's and held fixed over the sweep (the pressure curve is one
  speed's); the inertial force scales with the speed squared. The gas torque drives the
  yaw-dominated modes (thz, with y and thx through their coupling) at 1/h of their natural
  frequencies, which the piston force does not drive; summary.json lists the resonance speeds of
  each harmonic. Compare sweep_baseline (the paper's pump, 1st harmonic, no gas).
pump: pumps/gas_baseline.yaml
speeds: {start_rad_s: 1.0, stop_rad_s: 471.24, count: 201}
refinement: {points_per_side: 4}
variants:
  - {name: gas_and_inertia}

kind: sweep
title: "Beyond the paper: frequency sweep with the motor's torque ripple"
description: >
  The sweep of sweep_baseline with the motor's torque ripple about the shaft (pump z, 2nd
  harmonic, 0.5 N m; pumps/motor_ripple.yaml) beside the slider-crank force (harmonics 1 and 2):
  the ripple drives the yaw-dominated modes (thz, and y/thx through their coupling) at half their
  natural frequencies, which the piston force does not drive (sweep_baseline: the paper's pump,
  1st harmonic, no ripple); summary.json lists the resonance speeds of each harmonic. (From 1 rad/s: at rest the ripple transmits no net force and the cross-check of a
  zero force is round-off.)
pump: pumps/motor_ripple.yaml
speeds: {start_rad_s: 1.0, stop_rad_s: 471.24, count: 2001}
variants:
  - {name: with_ripple}

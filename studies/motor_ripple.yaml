kind: response
title: "Beyond the paper: the motor's torque ripple beside the slider-crank force, at 361 rad/s"
description: >
  The baseline at its running speed with a torque ripple about the shaft (pump z; 2nd harmonic of
  the crank speed, 0.5 N m zero-peak; assumptions in pumps/motor_ripple.yaml) added to the
  slider-crank force: the 1st harmonic is the crank's alone, the 2nd the crank's second harmonic
  (R/L times the first) and the ripple together, with their phases; amplitudes, energies and the
  transmitted force and moment per harmonic. Compare response_baseline (1st harmonic only).
pump: pumps/motor_ripple.yaml

kind: parametric
title: "Beyond the paper: inclination of springs 1-4 towards the centre of mass, 0-30 degrees"
description: >
  Springs 1-4 of the baseline inclined towards the centre of mass by 0, 5, ..., 30 degrees
  (variant key tilt_towards_centre_rad; rigidities and positions unchanged): natural
  frequencies tracked from the upright pump by mass-weighted MAC (a MAC falling below 1 is a mode
  shape changing as the mounts couple the DOF), energies and the transmitted force at the
  running speed 361 rad/s.
pump: pumps/baseline.yaml
variants:
  - {name: tilt_0deg}
  - {name: tilt_5deg, target: suspension, tilt_towards_centre_rad: 0.0872665}
  - {name: tilt_10deg, target: suspension, tilt_towards_centre_rad: 0.1745329}
  - {name: tilt_15deg, target: suspension, tilt_towards_centre_rad: 0.2617994}
  - {name: tilt_20deg, target: suspension, tilt_towards_centre_rad: 0.3490659}
  - {name: tilt_25deg, target: suspension, tilt_towards_centre_rad: 0.4363323}
  - {name: tilt_30deg, target: suspension, tilt_towards_centre_rad: 0.5235988}

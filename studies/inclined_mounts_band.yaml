kind: sweep
title: "Beyond the paper: transmitted force with springs 1-4 inclined 0, 15 and 30 degrees"
description: >
  Responses from 0 to 4500 rpm for springs 1-4 upright, inclined 15 and 30 degrees towards the
  centre of mass (variant key tilt_towards_centre_rad): amplitudes, energies and the force
  transmitted to the housing over the band, undamped as in the paper.
pump: pumps/baseline.yaml
speeds: {start_rad_s: 0.0, stop_rad_s: 471.24, count: 1001}
variants:
  - {name: upright}
  - {name: tilt_15deg, target: suspension, tilt_towards_centre_rad: 0.2617994}
  - {name: tilt_30deg, target: suspension, tilt_towards_centre_rad: 0.5235988}

kind: optimise
title: "Tap-test pump (updated model): suspension for the least band-worst transmitted force"
description: >
  The band-worst force design (transmitted force, worst over 2800-3600 rpm) of the tap-test
  pump's suspension rigidities, on the updated model (studies/pumps/tap_pump_updated.yaml). Together with
  tap_design_nominal.yaml it answers: does the
  recommended design change once the model is updated from the tap test?
pump: pumps/tap_pump_updated.yaml
objective: transmitted_force_N
speeds: {start_rad_s: 2800 rpm, stop_rad_s: 3600 rpm, count: 9}
measure: worst
variables:
  - {target: suspension, parameter: kxx, lower: 8 N/mm, upper: 30 N/mm, tie: {kyy: 1.0}}
  - {target: suspension, parameter: kzz, lower: 4 N/mm, upper: 15 N/mm}
constraints:
  resonance: {band_rad_s: [2800 rpm, 3600 rpm], margin: 0.1, side: below}
verification: {grid_per_axis: 9, multistart: 2, scipy: false}

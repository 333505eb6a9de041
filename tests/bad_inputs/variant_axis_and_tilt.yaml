# a variant giving both an axis and a tilt towards the centre
# expect: StudyError: variants[0].tilt_towards_centre_rad
# schema: valid
kind: sweep
title: Bad input case
pump: ../../studies/pumps/baseline.yaml
speeds: {start_rad_s: 10.0, stop_rad_s: 400.0, count: 5}
variants:
  - {name: both, target: suspension, axis: [0, 0, 1], tilt_towards_centre_rad: 0.2}

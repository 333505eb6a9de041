# a clearance direction whose length overflows (it disabled the clearance check)
# expect: StudyError: clearance[0].direction
# schema: valid
kind: transient
title: Bad input case
pump: ../../studies/pumps/baseline.yaml
profile:
  - {t_s: 0.0, speed_rad_s: 0.0}
  - {t_s: 0.3, speed_rad_s: 361.0}
samples: 100
clearance:
  - {name: top, point_m: [0.0, 0.0, 0.09], direction: [1.0e+200, 1.0e+200, 0], gap_m: 0.006}

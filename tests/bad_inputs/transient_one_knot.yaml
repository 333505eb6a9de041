# a profile of one point
# expect: StudyError: profile
# schema: invalid
kind: transient
title: Bad input case
pump: ../../studies/pumps/baseline.yaml
profile:
  - {t_s: 0.0, speed_rad_s: 0.0}
samples: 100

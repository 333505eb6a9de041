# a negative crank speed
# expect: StudyError: profile[1].speed_rad_s
# schema: invalid
kind: transient
title: Bad input case
pump: ../../studies/pumps/baseline.yaml
profile:
  - {t_s: 0.0, speed_rad_s: 0.0}
  - {t_s: 0.3, speed_rad_s: -361.0}
samples: 100

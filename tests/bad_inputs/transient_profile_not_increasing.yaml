# profile times not increasing
# expect: StudyError: profile[1].t_s
# schema: valid
kind: transient
title: Bad input case
pump: ../../studies/pumps/baseline.yaml
profile:
  - {t_s: 0.5, speed_rad_s: 0.0}
  - {t_s: 0.3, speed_rad_s: 361.0}
samples: 100

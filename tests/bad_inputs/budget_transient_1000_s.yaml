# a 1000 s run-up with a million output samples: refused with the estimate
# expect: StudyError: profile
# schema: valid
kind: transient
title: Work beyond the budget
pump: ../../studies/pumps/baseline.yaml
execution: {memory_GB: 16}
profile:
  - {t_s: 0.0, speed_rad_s: 0.0}
  - {t_s: 1000.0, speed_rad_s: 361.0}
samples: 1000000

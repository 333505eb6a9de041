# constraints.transient with 200,001 samples (694 MB and a hang): refused with the estimate
# expect: StudyError: constraints.transient.samples
# schema: valid
kind: optimise
title: Work beyond the budget
pump: ../../studies/pumps/baseline.yaml
execution: {memory_GB: 16}
objective: transmitted_force_N
speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 21}
measure: worst
variables:
  - {target: suspension, parameter: kzz, lower: 3700, upper: 18700}
constraints:
  transient:
    samples: 200001
    profile:
      - {t_s: 0.0, speed_rad_s: 0.0}
      - {t_s: 2.3, speed_rad_s: 361.0}
    clearance:
      - {name: side, point_m: [0.08, 0.0, 0.0], direction: [1, 0, 0], gap_m: 0.00062}

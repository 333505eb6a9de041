# robust objective: samples: 0
# expect: StudyError: objective.robust.samples
# schema: invalid
# requires-kind: optimise
kind: optimise
title: Bad robust objective
pump: ../../studies/pumps/baseline.yaml
objective:
  quantity: transmitted_force_N
  robust:
    scatter:
      - {target: suspension, parameter: kzz, distribution: normal, relative_sd: 0.05}
    samples: 0
variables:
  - {target: suspension, parameter: kzz, lower: 3700, upper: 18700}

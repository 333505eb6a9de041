# robust objective: an unknown measure
# expect: StudyError: objective.robust.measure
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
    samples: 8
    measure: median
variables:
  - {target: suspension, parameter: kzz, lower: 3700, upper: 18700}

# an optimise rigidity variable on springs given by their helical geometry
# expect: StudyError: variables[0].parameter
# schema: valid
kind: optimise
title: Bad input case
pump: ../../studies/pumps/baseline_column.yaml
objective: transmitted_force_N
variables:
  - {target: suspension, parameter: kzz, lower: 3700, upper: 18700}

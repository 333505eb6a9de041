# sobol_indices with a base N of 1 (printed S1 = 1.37 with a 4e-16 interval)
# expect: StudyError: samples
# schema: valid
# requires-kind: tolerance
kind: tolerance
title: Bad tolerance input
pump: ../../studies/pumps/baseline.yaml
scatter: [{target: suspension, parameter: kzz, distribution: normal, relative_sd: 0.05}]
samples: 1
sobol_indices: true
seed: 1
speed: 361.0

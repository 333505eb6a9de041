# a trillion samples, beyond the schema's maximum (the message says the maximum, not only >= 1)
# expect: StudyError: samples
# schema: invalid
# requires-kind: tolerance
kind: tolerance
title: Bad tolerance input
pump: ../../studies/pumps/baseline.yaml
scatter: [{target: suspension, parameter: kzz, distribution: normal, relative_sd: 0.05}]
samples: 1e12
seed: 1
speed: 361.0

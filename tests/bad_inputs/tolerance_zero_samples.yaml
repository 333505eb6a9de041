# zero samples
# expect: StudyError: samples
# schema: invalid
# requires-kind: tolerance
kind: tolerance
title: Bad tolerance input
pump: ../../studies/pumps/baseline.yaml
scatter: [{target: suspension, parameter: kzz, distribution: normal, relative_sd: 0.05}]
samples: 0
seed: 1
speed: 361.0

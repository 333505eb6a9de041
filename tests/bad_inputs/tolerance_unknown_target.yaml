# scatter target that names no spring
# expect: StudyError: scatter[0].target
# schema: valid
# requires-kind: tolerance
kind: tolerance
title: Bad tolerance input
pump: ../../studies/pumps/baseline.yaml
scatter: [{target: springs, parameter: kzz, distribution: normal, relative_sd: 0.05}]
samples: 16
seed: 1
speed: 361.0

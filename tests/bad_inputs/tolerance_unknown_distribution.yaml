# unknown scatter distribution
# expect: StudyError: scatter[0].distribution
# schema: invalid
# requires-kind: tolerance
kind: tolerance
title: Bad tolerance input
pump: ../../studies/pumps/baseline.yaml
scatter: [{target: suspension, parameter: kzz, distribution: gaussian, relative_sd: 0.05}]
samples: 16
seed: 1
speed: 361.0

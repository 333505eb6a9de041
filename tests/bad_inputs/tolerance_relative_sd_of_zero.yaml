# a relative sd of a parameter whose nominal value is 0 (it scattered nothing)
# expect: StudyError: scatter[0].relative_sd
# schema: valid
# requires-kind: tolerance
kind: tolerance
title: Bad tolerance input
pump: ../../studies/pumps/baseline.yaml
scatter: [{parameter: mass.Ixy, distribution: normal, relative_sd: 0.05}]
samples: 8
seed: 1
speed: 361.0

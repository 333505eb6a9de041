# a billion tolerance samples (hung past 120 s): refused with the estimate
# expect: StudyError: samples
# schema: valid
# requires-kind: tolerance
kind: tolerance
title: Work beyond the budget
pump: ../../studies/pumps/baseline.yaml
scatter: [{target: suspension, parameter: kzz, distribution: normal, relative_sd: 0.05}]
seed: 1
execution: {memory_GB: 16}
samples: 1000000000
speed: 361.0

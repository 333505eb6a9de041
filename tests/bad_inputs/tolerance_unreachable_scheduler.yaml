# Dask scheduler address that cannot be reached
# expect: StudyError: execution.scheduler
# schema: valid
# requires-kind: tolerance
kind: tolerance
title: Bad tolerance input
pump: ../../studies/pumps/baseline.yaml
scatter: [{target: suspension, parameter: kzz, distribution: normal, relative_sd: 0.05}]
execution: {scheduler: 'tcp://127.0.0.1:9'}
samples: 16
seed: 1
speed: 361.0

# ten million band speeds (a CasADi std::bad_alloc): refused with the estimate
# expect: StudyError: speeds.count
# schema: valid
# requires-kind: tolerance
kind: tolerance
title: Work beyond the budget
pump: ../../studies/pumps/baseline.yaml
scatter: [{target: suspension, parameter: kzz, distribution: normal, relative_sd: 0.05}]
seed: 1
execution: {memory_GB: 16}
samples: 64
speeds: {start_rad_s: 293.2, stop_rad_s: 377.0, count: 10000000}

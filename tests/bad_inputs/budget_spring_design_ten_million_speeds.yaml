# a spring design over ten million speeds (a 3 GB hang): refused with the estimate
# expect: StudyError: speeds.count
# schema: valid
kind: spring_design
title: Work beyond the budget
pump: ../../studies/pumps/baseline_column.yaml
execution: {memory_GB: 16}
speeds: {start_rad_s: 293.2, stop_rad_s: 377.0, count: 10000000}
variables:
  - {target: suspension, parameter: wire_diameter, lower: 0.0012, upper: 0.003}

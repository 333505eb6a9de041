# wire_diameter bounds in millimetres typed as metres (solved to a 2.4 m wire)
# expect: StudyError: variables[0].lower
# schema: valid
kind: spring_design
title: Bad input case
pump: ../../studies/pumps/baseline_column.yaml
speeds: {start_rad_s: 293.2, stop_rad_s: 377.0, count: 5}
variables:
  - {target: suspension, parameter: wire_diameter, lower: 1.6, upper: 2.4}

# a geometry variable on a spring given by rigidities (no wire, radius or coils to design)
# expect: StudyError: variables[0].target
# schema: valid
kind: spring_design
title: Bad input case
pump: ../../studies/pumps/baseline.yaml
speeds: {start_rad_s: 293.2, stop_rad_s: 377.0, count: 5}
variables:
  - {target: suspension, parameter: wire_diameter, lower: 0.0015, upper: 0.0025}

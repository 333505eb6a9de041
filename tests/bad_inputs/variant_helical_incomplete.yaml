# a helical variant on a spring given by rigidities, without the moduli a full geometry needs
# expect: StudyError: variants[0].helical.E
# schema: valid
kind: parametric
title: Bad input case
pump: ../../studies/pumps/baseline.yaml
variants:
  - {name: thin, target: suspension, helical: {wire_diameter: 0.0017, mean_radius: 0.007, active_coils: 6}}

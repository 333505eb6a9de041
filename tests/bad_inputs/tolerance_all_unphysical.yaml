# a scatter that leaves every sample unphysical (was an IndexError)
# expect: ModelError: scatter
# schema: valid
# requires-kind: tolerance
kind: tolerance
title: Bad tolerance input
pump: ../../studies/pumps/baseline.yaml
scatter: [{parameter: mass.Ixy, distribution: uniform, half_width: 1000}]
samples: 8
sampler: random
seed: 1
speeds: {start_rad_s: 293.2, stop_rad_s: 377.0, count: 5}

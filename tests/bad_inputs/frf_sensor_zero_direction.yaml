# a sensor direction of zero length
# expect: StudyError: sensors[0].direction
# schema: valid
kind: frf
title: Bad input case
pump: ../../studies/pumps/tap_pump.yaml
sensors: [{name: a1x, point: [0.05, 0.0, 0.0], direction: [0, 0, 0]}]
inputs: [{name: h1x, point: [0.05, 0.0, 0.0], direction: [1, 0, 0]}]
frequencies: {start_Hz: 2, stop_Hz: 50, count: 10}
damping_ratio: 0.02

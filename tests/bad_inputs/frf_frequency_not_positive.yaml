# a frequency band starting at 0 Hz
# expect: StudyError: frequencies.start_Hz
# schema: invalid
kind: frf
title: Bad input case
pump: ../../studies/pumps/tap_pump.yaml
sensors: [{name: a1x, point: [0.05, 0.0, 0.0], direction: [1, 0, 0]}]
inputs: [{name: h1x, point: [0.05, 0.0, 0.0], direction: [1, 0, 0]}]
frequencies: {start_Hz: 0, stop_Hz: 50, count: 10}
damping_ratio: 0.02

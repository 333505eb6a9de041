kind: frf
title: Tap-test pump, virtual tap test (accelerance)
description: >
  The FRFs a tap test of the nominal tap-test pump (studies/pumps/tap_pump.yaml) would measure:
  ten accelerometer channels on the block, three hammer impacts, 2 % modal damping.
pump: pumps/tap_pump.yaml
sensors:
  - {name: a1x, point: [60 mm, 45 mm, 40 mm], direction: [1, 0, 0]}
  - {name: a1y, point: [60 mm, 45 mm, 40 mm], direction: [0, 1, 0]}
  - {name: a1z, point: [60 mm, 45 mm, 40 mm], direction: [0, 0, 1]}
  - {name: a2x, point: [-60 mm, 45 mm, 40 mm], direction: [1, 0, 0]}
  - {name: a2z, point: [-60 mm, 45 mm, 40 mm], direction: [0, 0, 1]}
  - {name: a3y, point: [-60 mm, -45 mm, 40 mm], direction: [0, 1, 0]}
  - {name: a3z, point: [-60 mm, -45 mm, 40 mm], direction: [0, 0, 1]}
  - {name: a4x, point: [60 mm, -45 mm, -30 mm], direction: [1, 0, 0]}
  - {name: a4y, point: [60 mm, -45 mm, -30 mm], direction: [0, 1, 0]}
  - {name: a4z, point: [60 mm, -45 mm, -30 mm], direction: [0, 0, 1]}
inputs:
  - {name: h1x, point: [60 mm, 45 mm, 40 mm], direction: [1, 0, 0]}
  - {name: h2z, point: [-60 mm, -45 mm, 40 mm], direction: [0, 0, 1]}
  - {name: h3y, point: [60 mm, -45 mm, -30 mm], direction: [0, 1, 0]}
frequencies: {start_Hz: 2 Hz, stop_Hz: 60 Hz, count: 300}
damping_ratio: 0.02
quantity: accelerance

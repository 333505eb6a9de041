kind: calibrate
title: Calibration of the undisclosed inputs (spring layout, Ixx, crank radius)
reproduces: printed K, Table 2 frequencies and energies (inverse problem)
description: >
  Fits the five-parameter spring layout and Ixx to the printed K and the 18 Table 2
  frequencies, then the crank radius to the six published energies. Reads masses and
  rigidities from the pump file; ignores its positions, Ixx and crank radius.
pump: pumps/baseline.yaml
corners: suspension
centre: shockloop
ixx_starts: [0.10618, 0.010618]

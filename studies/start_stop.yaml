kind: transient
title: Baseline start (0 to 361 rad/s in 0.3 s) and stop (coast-down in 1.5 s), undamped
description: >
  The baseline pump, at rest in its static equilibrium, run up by the motor from 0 to 361 rad/s
  in 0.3 s, held for 1 s and coasting down to rest in 1.5 s, through every suspension
  resonance; the paper's undamped model with the exact slider-crank force. The clearance gaps
  to the shell are assumptions (the paper gives none): set them for your shell.
pump: pumps/baseline.yaml
profile:
  - {t_s: 0.0, speed_rad_s: 0.0}
  - {t_s: 0.3, speed_rad_s: 361.0}
  - {t_s: 1.3, speed_rad_s: 361.0}
  - {t_s: 2.8, speed_rad_s: 0.0}
samples: 20000
damping_ratio: 0.0
clearance:
  - {name: motor_top, point_m: [0.0, 0.0, 0.09], direction: radial_xy, gap_m: 0.006}
  - {name: crankcase_side, point_m: [0.08, 0.0, 0.0], direction: [1, 0, 0], gap_m: 0.005}

kind: optimise
title: "Beyond the paper: helical springs softened for transmitted force, under a sag limit and the clearance during start and stop"
description: >
  As studies/opt_sag.yaml (worst transmitted force over 2800-3600 rpm, 293.2-377.0 rad/s, 21
  speeds; helical springs 1-4 with Kxx = Kyy = (E/G) Kzz tied; Kzz, Ktheta_x, Ktheta_y free;
  static sag at most 2.0 mm), and the pump must not knock against the shell during a start and
  a stop: run up from rest (in its static equilibrium) to 361 rad/s in 0.3 s, held for 0.5 s
  (shorter than studies/start_stop.yaml's 1 s, to keep the NLP small), coasting down to rest in 1.5 s; exact
  slider-crank force, 2 % modal damping (the undamped model's free vibration never decays, so
  its peaks depend on the phase of the run-up's vibration when the coast-down starts, and so
  on the length of the hold). Every sample of the excursion every 0.5 ms stays
  within its gap inside the NLP; the optimum is re-simulated with CVODES. The gaps are
  assumptions (the paper gives none): chosen so that the opt_sag design would knock at the
  crankcase side; set them for your shell.
pump: pumps/baseline.yaml
objective: transmitted_force_N
speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 21}
measure: worst
variables:
  - {target: suspension, parameter: kzz, lower: 3700, upper: 18700, tie: {kxx: 2.6087, kyy: 2.6087}}
  - {target: suspension, parameter: ktx, lower: 0.5, upper: 5.0}
  - {target: suspension, parameter: kty, lower: 0.5, upper: 5.0}
constraints:
  max_sag_m: 0.002
  transient:
    profile:
      - {t_s: 0.0, speed_rad_s: 0.0}
      - {t_s: 0.3, speed_rad_s: 361.0}
      - {t_s: 0.8, speed_rad_s: 361.0}
      - {t_s: 2.3, speed_rad_s: 0.0}
    damping_ratio: 0.02
    clearance:
      - {name: motor_top, point_m: [0.0, 0.0, 0.09], direction: radial_xy, gap_m: 0.0003}
      - {name: crankcase_side, point_m: [0.08, 0.0, 0.0], direction: [1, 0, 0], gap_m: 0.00062}
verification: {grid_per_axis: 0, multistart: 0, scipy: false}

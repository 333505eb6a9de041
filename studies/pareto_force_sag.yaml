kind: pareto
title: "Beyond the paper: the trade-off between the force transmitted to the housing and the static sag"
description: >
  Helical springs 1-4 (Kxx = Kyy = (E/G) Kzz tied, FINDINGS.md s.1) as studies/opt_sag.yaml,
  but with no single sag limit: the whole front of band-worst transmitted force over 2800-3600
  rpm (293.2-377.0 rad/s, 21 speeds) against the static z sag under gravity, 30 points by the
  epsilon-constraint method with IPOPT. Free: Kzz of springs 1-4 within the paper's bounds
  (3700-18700 N/m) and Ktheta_x, Ktheta_y within 0.5-5 N m/rad. The price column says how many
  newtons of force one more metre of sag buys at each point; the knee is the recommended design.
pump: pumps/baseline.yaml
objectives:
  - {quantity: transmitted_force_N, measure: worst}
  - {quantity: sag_m}
speeds: {start_rad_s: 293.2153, stop_rad_s: 376.9911, count: 21}
variables:
  - {target: suspension, parameter: kzz, lower: 3700, upper: 18700, tie: {kxx: 2.6087, kyy: 2.6087}}
  - {target: suspension, parameter: ktx, lower: 0.5, upper: 5.0}
  - {target: suspension, parameter: kty, lower: 0.5, upper: 5.0}
points: 30
verification: {samples: 10000, seed: 1}

# Baseline pump of the paper (Table 1 and the printed M and K). SI units throughout:
# m, kg, s, rad, N/m, N m/rad, kg m^2.
mass:
  m: 6.159
  inertia: {Ixx: 0.010618, Iyy: 0.025819, Izz: 0.023880, Ixy: 0.0, Ixz: 0.005343, Iyz: 0.0}
gravity: 9.81
springs:
  - {name: spring1, group: suspension, position: [0.0302198, 0.0320097, -0.0524784], rigidity: {kxx: 19538, kyy: 19538, kzz: 7490, ktx: 1.1551, kty: 1.1551, ktz: 0}}
  - {name: spring2, group: suspension, position: [-0.0337606, 0.0320097, -0.0524784], rigidity: {kxx: 19538, kyy: 19538, kzz: 7490, ktx: 1.1551, kty: 1.1551, ktz: 0}}
  - {name: spring3, group: suspension, position: [-0.0337606, -0.0320097, -0.0524784], rigidity: {kxx: 19538, kyy: 19538, kzz: 7490, ktx: 1.1551, kty: 1.1551, ktz: 0}}
  - {name: spring4, group: suspension, position: [0.0302198, -0.0320097, -0.0524784], rigidity: {kxx: 19538, kyy: 19538, kzz: 7490, ktx: 1.1551, kty: 1.1551, ktz: 0}}
  - {name: shockloop, group: shockloop, position: [-0.0017704, 0.0, 0.0423069], rigidity: {kxx: 19538, kyy: 19538, kzz: 7490, ktx: 1.1551, kty: 1.1551, ktz: 0}}
excitation: {speed: 361.0, reciprocating_mass: 0.10779, crank_radius: 5.45e-3, rod_length: 2.18e-2, cylinder_offset: 0.01741, harmonics: [1]}
provenance:
  mass: "Paper's printed M, except Ixx = 0.010618 (printed 0.10618 is a typo: it breaks the triangle inequality of principal moments and misses every y-block frequency; FINDINGS.md s.2, fitted by studies/calibrate.yaml)."
  rigidity: "Paper's rounded per-spring values 19538 / 19538 / 7490 N/m (Table 1 geometry gives 19538.4 / 7489.8, FINDINGS.md s.1); ktx = kty = 1.1551 N m/rad given data, ktz = 0. The shockloop has the same six rigidities (the printed K totals are exactly 5x these)."
  position: "Not published. Fitted by studies/calibrate.yaml to the printed K and the 18 Table 2 frequencies: springs 1-4 at (c +- p, +- q, a), shockloop at (c, 0, h)."
  reciprocating_mass: "Printed 0.10779 kg (its parts 0.089 + 0.005 + 0.013779 sum to 0.107779)."
  crank_radius: "Not published; placeholder until calibrated from the published energies."
  rod_length: "Not published; L = 4 R, a typical value (assumption). Only the 2nd harmonic depends on it, and the paper's results use the 1st harmonic only."

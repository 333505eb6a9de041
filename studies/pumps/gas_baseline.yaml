# The baseline pump driven by its gas torque beside the slider-crank force (issue 18).
# Same mass, springs and slider crank as pumps/baseline.yaml. SI units, or a unit beside a value.
# ASSUMPTIONS (change them here): the shaft is along pump z and the crank turns positively about
# +z (a vertical-shaft hermetic compressor); the cylinder pressure is the shipped ideal cycle of
# R600a at the ASHRAE LBP point (gas/r600a_lbp.csv, made by gas/generate_curve.py, whose
# docstring states its assumptions); bore 22 mm; the shell at suction pressure (CoolProp,
# p_sat(-23.3 C) = 62.94 kPa); a motor of constant torque within a revolution (the body feels the
# whole torque fluctuation); the slider crank drives at harmonics [1, 2] (L = 4 R).
mass:
  m: 6.159
  inertia: {Ixx: 0.010618, Iyy: 0.025819, Izz: 0.023880, Ixy: 0.0, Ixz: 0.005343, Iyz: 0.0}
gravity: 9.81
springs:
  - {name: spring1, group: suspension, position: [0.0302203, 0.0320097, -0.0524784], rigidity: {kxx: 19538, kyy: 19538, kzz: 7490, ktx: 1.1551, kty: 1.1551, ktz: 0}}
  - {name: spring2, group: suspension, position: [-0.0337602, 0.0320097, -0.0524784], rigidity: {kxx: 19538, kyy: 19538, kzz: 7490, ktx: 1.1551, kty: 1.1551, ktz: 0}}
  - {name: spring3, group: suspension, position: [-0.0337602, -0.0320097, -0.0524784], rigidity: {kxx: 19538, kyy: 19538, kzz: 7490, ktx: 1.1551, kty: 1.1551, ktz: 0}}
  - {name: spring4, group: suspension, position: [0.0302203, -0.0320097, -0.0524784], rigidity: {kxx: 19538, kyy: 19538, kzz: 7490, ktx: 1.1551, kty: 1.1551, ktz: 0}}
  - {name: shockloop, group: shockloop, position: [-0.0017699, 0.0000000, 0.0423069], rigidity: {kxx: 19538, kyy: 19538, kzz: 7490, ktx: 1.1551, kty: 1.1551, ktz: 0}}
excitation:
  speed: 361.0
  reciprocating_mass: 0.10779
  crank_radius: 0.0054774
  rod_length: 0.0219096
  cylinder_offset: 0.01741
  harmonics: [1, 2]
  gas: {pressure: gas/r600a_lbp.csv, bore: 0.022, shell_pressure: 62940.0, harmonics: 10}  # 22 mm, 62.94 kPa
  motor: {model: constant_torque}
provenance:
  mass: "Paper's printed M, except Ixx = 0.010618 (printed 0.10618 is a typo: it breaks the triangle inequality of principal moments and misses every y-block frequency; FINDINGS.md s.2). studies/calibrate.yaml fits Ixx = 0.0106179 +- 1.9e-07, consistent with 0.010618."
  rigidity: "Paper's rounded per-spring values 19538 / 19538 / 7490 N/m (Table 1 geometry gives 19538.4 / 7489.8, FINDINGS.md s.1); ktx = kty = 1.1551 N m/rad given data, ktz = 0. The shockloop has the same six rigidities (the printed K totals are exactly 5x these)."
  position: "Not published. Fitted by studies/calibrate.yaml to the printed K and the 18 Table 2 frequencies (every residual within its printed digits): springs 1-4 at (c +- p, +- q, a), shockloop at (c, 0, h) with a = -0.0524784, h = 0.0423069, c = -0.0017699, p = 0.0319902, q = 0.0320097 m (rounded to 1e-7 m; 1-sigma from rounding about 1e-7 m, h 6e-7 m). Corner positions beyond these moments are not identifiable (rectangle chosen)."
  reciprocating_mass: "Printed 0.10779 kg (its parts 0.089 + 0.005 + 0.013779 sum to 0.107779)."
  crank_radius: "Not published. Calibrated by studies/calibrate.yaml from the six published paper-convention energies (Table 2): they read as truncated, not rounded; R in [5.4454, 5.5095] mm, midpoint taken (F1 = m_r R Omega^2 = 76.94 N)."
  rod_length: "Not published and not identifiable from the paper's results, which use the 1st harmonic only; L = 4 R, a typical value (assumption). Only the 2nd harmonic (amplitude R/L = 0.25 of the 1st here) depends on it. FINDINGS.md s.5: were the 2nd harmonic part of the paper's energies, only L/R >= 5 would fit them; with harmonics [1, 2] prefer L >= 5 R."
  gas: "Cylinder pressure: an ideal R600a cycle at the ASHRAE LBP point (evaporating -23.3 C, condensing 54.4 C), suction and discharge pressures from CoolProp, polytropic compression and re-expansion with the suction gas isentropic exponent, 10 % valve losses each side, 3 % clearance (studies/pumps/gas/generate_curve.py). Bore 22 mm (assumption: a domestic size, swept volume 4.2 cm^3 with the calibrated crank radius). Shell at suction pressure. Constant-torque motor (assumption)."

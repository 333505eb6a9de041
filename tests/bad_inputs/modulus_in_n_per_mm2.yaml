# helical E in N/mm^2 as printed in Table 1 (SI is Pa)
# expect: StudyError: pump.springs[0].helical.E
# schema: invalid
kind: modal
title: Bad input case
pump:
  mass: {m: 1.0, inertia: {Ixx: 0.01, Iyy: 0.01, Izz: 0.01, Ixy: 0.0, Ixz: 0.0, Iyz: 0.0}}
  gravity: 9.81
  springs:
    - {name: s1, position: [0.0, 0.0, 0.0], helical: {wire_diameter: 1.2e-3, mean_radius: 7.0e-3, active_coils: 1, E: 206842, G: 7.929e+10, ktx: 1.1551, kty: 1.1551, ktz: 0.1}}
  excitation: {speed: 361.0, reciprocating_mass: 0.1, crank_radius: 0.005, rod_length: 0.02, cylinder_offset: 0.0, harmonics: [1]}

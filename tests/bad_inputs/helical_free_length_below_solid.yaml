# a free length (5 mm) below the solid height (8 coils x 1 mm)
# expect: StudyError: pump.springs[0].helical.free_length
# schema: valid
kind: modal
title: Bad input case
pump:
  mass: {m: 1.0, inertia: {Ixx: 0.01, Iyy: 0.01, Izz: 0.01, Ixy: 0.0, Ixz: 0.0, Iyz: 0.0}}
  gravity: 9.81
  springs:
    - {name: s1, position: [0.0, 0.0, 0.0], helical: {wire_diameter: 1.0e-3, mean_radius: 0.005, active_coils: 6, E: 2.06842e+11, G: 7.929e+10, ktx: 1.0, kty: 1.0, ktz: 1.0, free_length: 0.005}}
  excitation: {speed: 361.0, reciprocating_mass: 0.1, crank_radius: 0.005, rod_length: 0.02, cylinder_offset: 0.0, harmonics: [1]}

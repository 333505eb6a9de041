# a unit on a dimensionless key (number of active coils)
# expect: StudyError: pump.springs[0].helical.active_coils
# schema: invalid
kind: modal
title: Bad input case
pump:
  mass: {m: 1.0, inertia: {Ixx: 0.01, Iyy: 0.01, Izz: 0.01, Ixy: 0.0, Ixz: 0.0, Iyz: 0.0}}
  gravity: 9.81
  springs:
    - {name: s1, position: [0.0, 0.0, 0.0], helical: {wire_diameter: 1.2 mm, mean_radius: 7 mm, active_coils: 3 mm, E: 206.8 GPa, G: 79.29 GPa, ktx: 1.0, kty: 1.0, ktz: 1.0}}
  excitation: {speed: 361.0, reciprocating_mass: 0.1, crank_radius: 0.005, rod_length: 0.02, cylinder_offset: 0.0, harmonics: [1]}

# a hysteretic loss factor and a viscous c together (the README says or; they were summed)
# expect: StudyError: pump.springs[0].damping.c
# schema: valid
kind: modal
title: Bad input case
pump:
  mass: {m: 1.0, inertia: {Ixx: 0.01, Iyy: 0.01, Izz: 0.01, Ixy: 0.0, Ixz: 0.0, Iyz: 0.0}}
  gravity: 9.81
  springs:
    - {name: s1, position: [0.0, 0.0, 0.0], rigidity: {kxx: 10000, kyy: 10000, kzz: 10000, ktx: 1.0, kty: 1.0, ktz: 1.0}, damping: {loss_factor: 0.02, c: [1, 1, 1, 0, 0, 0]}}
  excitation: {speed: 361.0, reciprocating_mass: 0.1, crank_radius: 0.005, rod_length: 0.02, cylinder_offset: 0.0, harmonics: [1]}

# slider_crank: false with loads: [] (nothing drives the pump: a zero response)
# expect: StudyError: pump.excitation.slider_crank
# schema: valid
kind: modal
title: Bad input case
pump:
  mass: {m: 1.0, inertia: {Ixx: 0.01, Iyy: 0.01, Izz: 0.01, Ixy: 0.0, Ixz: 0.0, Iyz: 0.0}}
  gravity: 9.81
  springs:
    - {name: s1, position: [0.0, 0.0, 0.0], rigidity: {kxx: 10000, kyy: 10000, kzz: 10000, ktx: 1.0, kty: 1.0, ktz: 1.0}}
  excitation: {speed: 361.0, reciprocating_mass: 0.1, crank_radius: 0.005, rod_length: 0.02, cylinder_offset: 0.0, harmonics: [1], slider_crank: false, loads: []}

kind: springs
title: Spring rigidities from the Table 1 geometry
reproduces: Table 1
description: >
  Compressive and shear rigidities of one helical spring from the Table 1 wire diameter, mean
  coil radius and moduli (SI units: 1.2 mm, 7 mm, 206842 N/mm^2, 79290 N/mm^2), the wire's
  second moment of area, and the reciprocating mass from its printed parts.
pump: pumps/baseline.yaml
helical: {wire_diameter: 1.2e-3, mean_radius: 7.0e-3, active_coils: 1, E: 206842.0e6, G: 79290.0e6, ktx: 1.1551, kty: 1.1551, ktz: 0.0}
reciprocating_parts: {piston: 0.089, wrist_pin: 0.005, connecting_rod: 0.013779}

# TRUE pump of the synthetic tap test (written by studies/tap_test/generate.py).
mass: {"m": 7.4, "inertia": {"Ixx": 0.0135, "Iyy": 0.03255, "Izz": 0.028, "Ixy": 0.0, "Ixz": 0.004, "Iyz": 0.0}}
gravity: 9.81
springs:
  - {"name": "spring1", "group": "suspension", "position": [0.036, 0.038, -0.055], "rigidity": {"kxx": 13600.0, "kyy": 13600.0, "kzz": 8200.0, "ktx": 1.0, "kty": 1.0, "ktz": 0.0}}
  - {"name": "spring2", "group": "suspension", "position": [-0.034, 0.038, -0.055], "rigidity": {"kxx": 13600.0, "kyy": 13600.0, "kzz": 8200.0, "ktx": 1.0, "kty": 1.0, "ktz": 0.0}}
  - {"name": "spring3", "group": "suspension", "position": [-0.034, -0.038, -0.055], "rigidity": {"kxx": 13600.0, "kyy": 13600.0, "kzz": 8200.0, "ktx": 1.0, "kty": 1.0, "ktz": 0.0}}
  - {"name": "spring4", "group": "suspension", "position": [0.036, -0.038, -0.055], "rigidity": {"kxx": 13600.0, "kyy": 13600.0, "kzz": 8200.0, "ktx": 1.0, "kty": 1.0, "ktz": 0.0}}
  - {"name": "shockloop", "group": "shockloop", "position": [-0.004, 0.0, 0.046], "rigidity": {"kxx": 9000.0, "kyy": 9000.0, "kzz": 4000.0, "ktx": 0.5, "kty": 0.5, "ktz": 0.0}}
excitation: {"speed": 361.0, "reciprocating_mass": 0.11, "crank_radius": 0.0055, "rod_length": 0.022, "cylinder_offset": 0.017, "harmonics": [1]}
provenance: {"truth": "synthetic: studies/tap_test/generate.py TRUTH; everything else as studies/pumps/tap_pump.yaml", "suspension.kxx": "13600 N/m = 0.85 x nominal 16000", "suspension.kyy": "13600 N/m = 0.85 x nominal 16000", "mass.Iyy": "0.03255 kg m^2 = 1.05 x nominal 0.031"}

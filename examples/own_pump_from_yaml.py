"""Your own pump from a YAML file: its modes and its steady-state response at 3450 rpm.

Run from anywhere: ``python examples/own_pump_from_yaml.py [pump.yaml]`` (default: the paper's
baseline pump, ``studies/pumps/baseline.yaml``; write your own in the same format,
``casadi-model schema --pump`` prints what it may hold).
"""

import sys
from pathlib import Path

import numpy as np

import casadi_model as cm

ROOT = Path(__file__).resolve().parents[1]
path = sys.argv[1] if len(sys.argv) > 1 else ROOT / "studies" / "pumps" / "baseline.yaml"

pump = cm.load_pump(path)  # validated: a bad file is a one-line CasadiModelError
modes = cm.modal_analysis(pump)
print(modes.to_frame()[["mode", "omega_rad_s", "f_Hz", "dominant_dof"]].to_string(index=False))

speed = 3450 * 2 * np.pi / 60  # 3450 rpm in rad/s (everything inside is SI)
response = cm.steady_state(pump, speed=speed)
print(f"\nsteady state at 3450 rpm = {speed:.2f} rad/s (static sag, then first harmonic):")
print(response.to_frame().to_string(index=False))
print(f"transmitted force amplitude: {response.transmitted_force_N[0]:.3f} N")
print(f"total energy (paper convention): {response.energy['paper_total_J']:.5f} J")

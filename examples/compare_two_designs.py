"""Two designs compared in one figure: the baseline pump and one with stiffer suspension
springs (Kzz = 12000 N/m), swept from 0 to 4500 rpm and plotted on one axes.

``python examples/compare_two_designs.py [figure.png]`` (without a file name the figure is
shown on screen).
"""

import sys
from pathlib import Path

import matplotlib.pyplot as plt

import casadi_model as cm

ROOT = Path(__file__).resolve().parents[1]
pump = cm.load_pump(ROOT / "studies" / "pumps" / "baseline.yaml")

# The second design, as a study's `variants:` would write it; in code the same change is
# pump.with_rigidity("suspension", {"kzz": 12000.0}).
stiffer = {"name": "Kzz 12000 N/m", "target": "suspension", "rigidity": {"kzz": 12000.0}}
speeds = {"start_rad_s": 0.0, "stop_rad_s": 471.24, "count": 2001}  # 0-4500 rpm
damping = 0.02  # 2 % modal damping keeps the resonance peaks finite
sweeps = cm.sweep(pump, speeds, variants=[{"name": "baseline"}, stiffer], damping_ratio=damping)

fig, ax = plt.subplots(figsize=(7, 4))
for s in sweeps:
    ax.semilogy(s.omega_rad_s, s["x_amp_m"] * 1e3, label=s.variant)
ax.set_xlabel("crank speed Omega (rad/s)")
ax.set_ylabel("x amplitude, first harmonic (mm)")
ax.set_title(f"Two designs, modal damping {damping:g}")
ax.legend()
fig.tight_layout()

table = sweeps.to_frame()
peaks = table.loc[table.groupby("variant")["x_amp_m"].idxmax(), ["variant", "omega_rad_s"]]
print("speed of the largest x amplitude (rad/s):")
print(peaks.to_string(index=False))
if len(sys.argv) > 1:
    fig.savefig(sys.argv[1], dpi=100)
    print(f"wrote {sys.argv[1]}")
else:
    plt.show()

"""A results folder loaded back and re-plotted: the baseline sweep's x amplitude and the
force transmitted to the housing, from results/sweep_baseline/sweep.csv, in rpm.

``python examples/replot_results_folder.py [figure.png]`` (without a file name the figure is
shown on screen). No model is evaluated: the numbers are the ones the study saved.
"""

import sys
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import casadi_model as cm

ROOT = Path(__file__).resolve().parents[1]
result = cm.StudyResult.load(ROOT / "results" / "sweep_baseline")
sweep = result.to_pandas("sweep")
finite = sweep[np.isfinite(sweep["x_amp_m"]) & (sweep["resonance"] == 0)]
rpm = finite["omega_rad_s"] * 60 / (2 * np.pi)

fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
top.semilogy(rpm, finite["x_amp_m"] * 1e3, label="x amplitude")
top.set_ylabel("x amplitude (mm)")
bottom.semilogy(rpm, finite["transmitted_force_N"], color="C1", label="transmitted force")
bottom.set_ylabel("transmitted force (N)")
bottom.set_xlabel("crank speed (rpm)")
for ax in (top, bottom):
    ax.legend()
top.set_title(result.summary.get("title", "sweep_baseline"))
fig.tight_layout()

print(
    f"{len(sweep)} speeds read back; figures saved with the study: {', '.join(result.figure_files)}"
)
if len(sys.argv) > 1:
    fig.savefig(sys.argv[1], dpi=100)
    print(f"wrote {sys.argv[1]}")
else:
    plt.show()

"""Update a pump model from a tap test, in Python: the shipped synthetic tap test
(``studies/update_tap_test.yaml``, data made by ``studies/tap_test/generate.py`` from a stated
true pump), the updated parameters with their 95 % intervals beside the truth, the
before/after correlation, and the MAC figure.

Run from anywhere: ``python examples/update_from_tap_test.py [mac.png]``.
"""

import sys
from pathlib import Path

import casadi_model as cm

ROOT = Path(__file__).resolve().parents[1]
out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("update_mac.png")

result = cm.run(ROOT / "studies" / "update_tap_test.yaml")  # nothing written yet
table = result.to_pandas("parameters")
truth = cm.load_pump(ROOT / "studies" / "tap_test" / "true_pump.yaml")
true_values = {
    "suspension.kxx": truth.springs[0].rigidity.kxx,
    "suspension.kyy": truth.springs[0].rigidity.kyy,
    "suspension.kzz": truth.springs[0].rigidity.kzz,
    "mass.Ixx": truth.mass.Ixx,
    "mass.Iyy": truth.mass.Iyy,
}
table["true"] = table.parameter.map(true_values)
table["truth_in_ci95"] = (table.ci95_low <= table.true) & (table.true <= table.ci95_high)
print(table[["parameter", "initial", "updated", "ci95_low", "ci95_high", "true",
             "truth_in_ci95"]].to_string(index=False))  # fmt: skip
corr = result.to_pandas("correlation")
print(corr[["mode", "use", "f_measured_Hz", "error_initial_pct", "error_updated_pct",
            "mac_updated"]].to_string(index=False))  # fmt: skip
rms = result.summary["residual_rms"]
print(f"weighted residual rms: {rms['initial']:.3g} -> {rms['updated']:.3g}")

# the updated pump file every other kind runs on (result.save(folder) writes it)
text = result.texts["updated_pump.yaml"]
print(text.splitlines()[0])
result.figure("mac").savefig(out)
print(f"wrote {out}")

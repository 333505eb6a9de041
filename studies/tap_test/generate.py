"""Generate the synthetic tap test of studies/update_tap_test.yaml from a stated "true" pump.

The true pump is the nominal tap-test pump (studies/pumps/tap_pump.yaml) with the suspension
springs 15 % softer laterally (kxx, kyy x 0.85) and the inertia Iyy 5 % heavier. Its modes,
read by the study's ten sensors, are "measured" with noise: each frequency with a standard
deviation of 0.2 % (written as ``sd_Hz``), each shape entry with 0.01 of the shape's largest
entry, from a fixed seed. Writes, beside this script,

* ``true_pump.yaml``: the true pump (a pump file every kind can run);
* ``modes.csv``: ``mode, f_Hz, damping_ratio, sd_Hz`` and one column per sensor;
* ``frf.uff``: the accelerances of the study's three impacts at the ten sensors, 2-33.92 Hz in
  400 lines of 0.08 Hz, 2 % modal damping, with 2 % complex noise on each line (UFF 58, by ``pyuff``).

Run: ``.venv/bin/python studies/tap_test/generate.py`` (deterministic; rerunning rewrites the
same files).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from casadi_model.frf import frf_lines, write_uff
from casadi_model.loader import load_study
from casadi_model.measured import modes_frame
from casadi_model.results import atomic_write_text
from casadi_model.sensors import sensors_from
from casadi_model.updating import model_modes_at_sensors

HERE = Path(__file__).resolve().parent
STUDY = HERE.parent / "update_tap_test.yaml"
#: The truth: factors on the nominal values.
TRUTH = {"suspension.kxx": 0.85, "suspension.kyy": 0.85, "mass.Iyy": 1.05}
FREQUENCY_SD = 0.002  # relative
SHAPE_SD = 0.01  # of the largest entry of each shape
DAMPING_RATIO = 0.02
SEED = 20261130
FRF_NOISE = 0.02  # relative, complex, per line


def true_pump(nominal):
    """The nominal pump with the :data:`TRUTH` factors applied."""
    k = nominal.springs[0].rigidity
    pump = nominal.with_rigidity(
        "suspension",
        {"kxx": k.kxx * TRUTH["suspension.kxx"], "kyy": k.kyy * TRUTH["suspension.kyy"]},
    )
    return replace(pump, mass=replace(pump.mass, Iyy=pump.mass.Iyy * TRUTH["mass.Iyy"]))


def measured_modes(pump, sensors, rng):
    """The noisy ``modes.csv`` table of a pump."""
    modal, shapes = model_modes_at_sensors(pump, sensors)
    f = modal.f_Hz * (1 + FREQUENCY_SD * rng.standard_normal(6))
    noisy = shapes + SHAPE_SD * np.abs(shapes).max(axis=0) * rng.standard_normal(shapes.shape)
    return modes_frame(
        np.arange(1, 7),
        f,
        noisy,
        [s.name for s in sensors],
        sd_Hz=FREQUENCY_SD * modal.f_Hz,
        damping_ratio=np.full(6, DAMPING_RATIO),
    )


def main() -> None:
    study = load_study(STUDY)
    sensors = sensors_from(study.settings["sensors"], STUDY, "sensors")
    truth = true_pump(study.pump)
    rng = np.random.default_rng(SEED)
    frame = measured_modes(truth, sensors, rng)
    atomic_write_text(HERE / "modes.csv", frame.to_csv(index=False, float_format="%.8g"))
    atomic_write_text(HERE / "true_pump.yaml", true_pump_text(study.pump, truth))
    inputs = sensors_from(study.settings["inputs"], STUDY, "inputs")
    f, H = measured_frf(truth, sensors, inputs, rng)
    write_uff(HERE / "frf.uff.tmp", f, H, sensors, inputs, "accelerance")
    (HERE / "frf.uff.tmp").replace(HERE / "frf.uff")
    print(f"wrote {HERE / 'modes.csv'}, {HERE / 'frf.uff'} and {HERE / 'true_pump.yaml'}")


def measured_frf(pump, sensors, inputs, rng):
    """``(f_Hz, H)``: the pump's accelerances with complex noise (:data:`FRF_NOISE`)."""
    f = np.arange(25, 425) * 0.08  # 2.00 .. 33.92 Hz: lines on the grid k df (as from an FFT)
    H = frf_lines(pump, sensors, inputs, f, DAMPING_RATIO, "accelerance")
    noise = FRF_NOISE * (rng.standard_normal(H.shape) + 1j * rng.standard_normal(H.shape))
    return f, H * (1 + noise)


def true_pump_text(nominal, truth) -> str:
    """The true pump as a pump file, its provenance naming each changed value."""
    import json

    from casadi_model.pump import pump_to_mapping

    m = pump_to_mapping(truth)
    k0, k1 = nominal.springs[0].rigidity, truth.springs[0].rigidity
    provenance = {
        "truth": "synthetic: studies/tap_test/generate.py TRUTH; everything else as "
        "studies/pumps/tap_pump.yaml",
        "suspension.kxx": f"{k1.kxx:g} N/m = {TRUTH['suspension.kxx']} x nominal {k0.kxx:g}",
        "suspension.kyy": f"{k1.kyy:g} N/m = {TRUTH['suspension.kyy']} x nominal {k0.kyy:g}",
        "mass.Iyy": f"{truth.mass.Iyy:g} kg m^2 = {TRUTH['mass.Iyy']} x nominal "
        f"{nominal.mass.Iyy:g}",
    }
    lines = [
        "# TRUE pump of the synthetic tap test (written by studies/tap_test/generate.py).",
        "mass: " + json.dumps(m["mass"]),
        "gravity: " + json.dumps(m["gravity"]),
        "springs:",
        *[f"  - {json.dumps(s)}" for s in m["springs"]],
        "excitation: " + json.dumps(m["excitation"]),
        "provenance: " + json.dumps(provenance),
    ]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()

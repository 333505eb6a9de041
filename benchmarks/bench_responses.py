"""Benchmark (not a test): sweep throughput beside its references, the sweep study end to end,
its peak memory, the CSV writer and the figures.

Run from the repository root::

    .venv/bin/python benchmarks/bench_responses.py

Every figure is measured beside its reference in the same run:

* the sweep kernel (:func:`casadi_model.sweeps.modal_sweep`, every output) in speeds per second
  of one core, beside a numpy batched 6x6 solve computing the same outputs, the previous modal
  superposition (full complex modal matrices and 6x6 quadratic forms, forces mapped through
  CasADi at every speed; kept here as the reference) and the mapped CasADi response Function;
* the CSV writer (:mod:`casadi_model.tabular`) beside ``DataFrame.to_csv``;
* a figure of a million points, decimated (:mod:`casadi_model.decimate`) and raw;
* ``casadi-model run`` of the baseline sweep with 1e6 speeds (CSV and figures) and with 1e7
  speeds (CSV, and Parquet), wall time and peak memory (RSS of the child process).
"""

from __future__ import annotations

import io
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from casadi_model.assembly import model_for, model_key, parameter_vector
from casadi_model.loader import load_pump
from casadi_model.response import modal_damping_matrix, modal_of
from casadi_model.sweeps import (
    NUMERIC_COLUMNS,
    casadi_sweep,
    driven_modes,
    force_of_speed,
    modal_sweep,
)
from casadi_model.sweeps.forces import mapped_forces
from casadi_model.sweeps.loaded import _loaded_modal_chunk

ROOT = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "CASADI_MODEL_QUIET": "1", "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}


def best_time(fn, repeat: int = 3) -> float:
    """Best wall time (s) of ``fn()`` over ``repeat`` runs."""
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def throughput(fn, n: int, repeat: int = 3) -> float:
    """Best speeds per second of ``fn(speeds)`` over ``repeat`` runs."""
    w = np.linspace(0.0, 471.24, n)
    return n / best_time(lambda: fn(w), repeat)


# ------------------------------------------------------------------ references


class _Model:
    """M, K, x_s, modes and the forces Function of a pump (from the CasADi Functions)."""

    def __init__(self, pump, zeta=0.0):
        import casadi as ca

        model, p = model_for(pump), parameter_vector(pump)
        self.M = model.evaluate("mass_matrix", p)
        self.K = model.evaluate("stiffness_matrix", p)
        self.x_s = model.evaluate("static_displacement", p).ravel()
        self.modal = modal_of(pump)
        self.C = modal_damping_matrix(self.modal, zeta)
        self.zeta = zeta
        self.harmonics = tuple(pump.excitation.harmonics)
        w = ca.SX.sym("Omega")
        self.forces = ca.Function("f", [w], force_of_speed(model_key(pump))(ca.DM(p), w))
        f1, fh = (np.asarray(v) for v in self.forces(1.0))
        self.keep = driven_modes(self.modal, np.hstack([f1, fh])).astype(float)


def _quadratic(A, X):
    if np.iscomplexobj(X):
        return np.real(np.sum(X.conj() * (A @ X), axis=0))
    return np.sum(X * (A @ X), axis=0)


def previous_modal_sweep(m: _Model, w_all, chunk: int = 250_000) -> dict:
    """The previous kernel: forces mapped through CasADi at every speed, full modal matrices,
    6x6 quadratic forms (the package's modal_sweep before the modal-constants kernel; it lives
    on in :func:`casadi_model.sweeps.loaded._loaded_modal_chunk`, the path of pumps with extra loads)."""
    phi, omega = m.modal.shapes, m.modal.omega_rad_s
    out_all = {k: np.empty_like(w_all) for k in NUMERIC_COLUMNS}
    for s in range(0, w_all.size, chunk):
        w = w_all[s : s + chunk]
        F1, Fh = mapped_forces(m.forces, w, len(m.harmonics))
        with np.errstate(invalid="ignore"):
            out = _loaded_modal_chunk(
                w, F1, Fh, m.harmonics, phi, omega, m.keep, m.zeta, m.M, m.K, m.C, m.x_s
            )
        for k in NUMERIC_COLUMNS:
            out_all[k][s : s + chunk] = out[k]
    return out_all


def numpy_batched_solve(m: _Model, w_all, F1_all, chunk: int = 65_536) -> dict:
    """Every output by a numpy batched 6x6 solve ``(K - w^2 M) X = F`` per speed (first
    harmonic); the forces ``F1_all`` (6, n) are given (mapped through CasADi beforehand, not
    timed: the reference is the numpy solve alone)."""
    out_all = {k: np.empty_like(w_all) for k in NUMERIC_COLUMNS}
    M, K = m.M, m.K
    for s in range(0, w_all.size, chunk):
        w = w_all[s : s + chunk]
        F1 = F1_all[:, s : s + chunk]
        A = K[None] - (w**2)[:, None, None] * M[None]
        X = np.linalg.solve(A, F1.T[:, :, None])[:, :, 0].T  # (6, n)
        x = m.x_s[:, None] + X
        out = {
            "x_amp_m": np.abs(X[0]),
            "thy_amp_rad": np.abs(X[4]),
            "paper_kinetic_J": w**2 / 2 * _quadratic(M, x),
            "paper_potential_J": 0.5 * _quadratic(K, x),
        }
        out["paper_total_J"] = out["paper_kinetic_J"] + out["paper_potential_J"]
        ck, cp = w**2 / 4 * _quadratic(M, X), 0.25 * _quadratic(K, X)
        T = K @ X
        out.update(
            {
                "cycle_mean_kinetic_J": ck,
                "cycle_mean_potential_J": cp,
                "cycle_mean_total_J": ck + cp,
                "transmitted_force_N": np.sqrt((T[0:3] ** 2).sum(axis=0)),
                "transmitted_moment_Nm": np.sqrt((T[3:6] ** 2).sum(axis=0)),
            }
        )
        for k in NUMERIC_COLUMNS:
            out_all[k][s : s + chunk] = out[k]
    return out_all


# ------------------------------------------------------------------ study runs


def _cli() -> list[str]:
    cli = Path(sys.executable).with_name("casadi-model")
    return [str(cli)] if cli.exists() else [sys.executable, "-m", "casadi_model"]


_MEASURE = (
    "import resource, subprocess, sys, time; t = time.perf_counter(); "
    "subprocess.run(sys.argv[1:], check=True, capture_output=True); "
    "print(time.perf_counter() - t, "
    "resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)"
)


def run_measured(args) -> tuple[float, float]:
    """``(wall s, peak RSS MB)`` of a command in a fresh child process."""
    proc = subprocess.run(
        [sys.executable, "-c", _MEASURE, *args],
        cwd=ROOT,
        env=ENV,
        check=True,
        capture_output=True,
        text=True,
    )
    wall, rss_kb = proc.stdout.split()
    return float(wall), float(rss_kb) / 1024.0


def sweep_study(tmp: Path, count: int, fmt: str = "csv") -> Path:
    """A copy of studies/sweep_baseline.yaml with ``count`` uniform speeds."""
    text = (ROOT / "studies" / "sweep_baseline.yaml").read_text()
    text = text.replace("count: 2001", f"count: {count}").replace(
        "pump: pumps/baseline.yaml", f"pump: {ROOT / 'studies' / 'pumps' / 'baseline.yaml'}"
    )
    path = tmp / f"sweep_{count}_{fmt}.yaml"
    path.write_text(text + f"output: {{format: {fmt}}}\n")
    return path


def study_rows(tmp: Path, big: bool = True) -> list[dict]:
    rows = []
    cases = [(1_000_000, "csv"), (1_000_000, "parquet")]
    if big:
        cases += [(10_000_000, "csv"), (10_000_000, "parquet")]
    for count, fmt in cases:
        out = tmp / f"out_{count}_{fmt}"
        wall, rss = run_measured(
            [*_cli(), "run", str(sweep_study(tmp, count, fmt)), "--out", str(out)]
        )
        size = sum(f.stat().st_size for f in out.iterdir()) / 1e6
        label = f"{count:.0e}".replace("+0", "")
        note = (
            f"casadi-model run of sweep_baseline with {count} uniform speeds "
            f"(+183 refinement), {fmt} table, 5 figures, notes; fresh process, imports "
            f"included; {os.cpu_count()} cores; folder {size:.0f} MB"
        )
        rows += [
            {
                "benchmark": f"sweep_study_{label}_{fmt}.wall",
                "value": wall,
                "unit": "s",
                "note": note + "; goal <= 5 s at 1e6",
            },
            {
                "benchmark": f"sweep_study_{label}_{fmt}.peak_rss",
                "value": rss,
                "unit": "MB",
                "note": "peak resident memory of that run; goal <= 2048 MB, "
                "not growing with the speeds",
            },
        ]
        for f in out.iterdir():
            f.unlink()
        out.rmdir()
    return rows


# ------------------------------------------------------------------ rows


def kernel_rows(n: int = 1_000_000) -> list[dict]:
    pump = load_pump(ROOT / "studies" / "pumps" / "baseline.yaml")
    two = pump.with_excitation(harmonics=(1, 2))
    m1 = _Model(pump)
    fast = throughput(lambda w: modal_sweep(pump, w), n)
    fast2 = throughput(lambda w: modal_sweep(two, w), n)
    w = np.linspace(0.0, 471.24, n)
    F1 = mapped_forces(m1.forces, w, 1)[0]
    solve = n / best_time(lambda: numpy_batched_solve(m1, w, F1))
    prev = throughput(lambda w: previous_modal_sweep(m1, w), n)
    prev2 = throughput(lambda w: previous_modal_sweep(_Model(two), w), n)
    casadi = throughput(lambda w: casadi_sweep(pump, w), 100_000, repeat=1)
    every = "every output (x, theta_y amplitudes, 8 energies, transmitted force and moment)"
    return [
        {
            "benchmark": "sweep_kernel.modal_constants_h1",
            "unit": "speeds/s",
            "value": fast,
            "note": f"modal_sweep, {n:.0e} speeds, harmonics [1], {every}, one core, best of 3; "
            "goal >= 1e7",
        },
        {
            "benchmark": "sweep_kernel.modal_constants_h12",
            "unit": "speeds/s",
            "value": fast2,
            "note": f"modal_sweep, {n:.0e} speeds, harmonics [1, 2], best of 3",
        },
        {
            "benchmark": "sweep_kernel.ref_numpy_batched_solve_h1",
            "unit": "speeds/s",
            "value": solve,
            "note": "reference: numpy batched 6x6 solve, same outputs, forces "
            "precomputed (not timed), same run",
        },
        {
            "benchmark": "sweep_kernel.ref_previous_modal_h1",
            "unit": "speeds/s",
            "value": prev,
            "note": "reference: the previous modal superposition (forces mapped per speed)",
        },
        {
            "benchmark": "sweep_kernel.ref_previous_modal_h12",
            "unit": "speeds/s",
            "value": prev2,
            "note": "reference: the previous modal superposition, harmonics [1, 2]",
        },
        {
            "benchmark": "sweep_kernel.ref_casadi_map_h1",
            "unit": "speeds/s",
            "value": casadi,
            "note": "reference: mapped CasADi response Function (cross-check path), 1e5 speeds",
        },
        {
            "benchmark": "sweep_kernel.ratio_vs_numpy_solve",
            "unit": "x",
            "value": fast / solve,
            "note": "modal_constants_h1 / ref_numpy_batched_solve_h1; goal >= 10",
        },
        {
            "benchmark": "sweep_kernel.ratio_vs_previous_modal",
            "unit": "x",
            "value": fast / prev,
            "note": "modal_constants_h1 / ref_previous_modal_h1",
        },
    ]


def writer_rows(n: int = 1_000_000) -> list[dict]:
    from casadi_model.tabular import write_csv

    pump = load_pump(ROOT / "studies" / "pumps" / "baseline.yaml")
    frame = modal_sweep(pump, np.linspace(0.0, 471.24, n), variant="baseline").to_frame()
    fast = best_time(lambda: write_csv(io.BytesIO(), frame), 2)
    one = best_time(lambda: write_csv(io.BytesIO(), frame, threads=1), 1)
    part = frame.iloc[:100_000]
    ref = (
        best_time(
            lambda: part.to_csv(
                io.StringIO(), index=False, float_format="%.10g", lineterminator="\n"
            ),
            1,
        )
        * n
        / len(part)
    )
    return [
        {
            "benchmark": "csv_writer.tabular",
            "unit": "s",
            "value": fast,
            "note": f"casadi_model.tabular.write_csv, {n:.0e} sweep rows, 13 columns, in memory, "
            f"{min(2, os.cpu_count() or 1)} threads",
        },
        {
            "benchmark": "csv_writer.tabular_one_thread",
            "unit": "s",
            "value": one,
            "note": "the same, one thread",
        },
        {
            "benchmark": "csv_writer.ref_pandas_to_csv",
            "unit": "s",
            "value": ref,
            "note": "reference: DataFrame.to_csv(float_format='%.10g') (1e5 rows, scaled)",
        },
    ]


def figure_rows(n: int = 1_000_000) -> list[dict]:
    import matplotlib

    matplotlib.use("Agg")
    from casadi_model.decimate import extreme_rows
    from casadi_model.plotting import plot_sweep, save_figure

    pump = load_pump(ROOT / "studies" / "pumps" / "baseline.yaml")
    s = modal_sweep(pump, np.linspace(0.0, 471.24, n))
    with tempfile.TemporaryDirectory() as tmp:

        def draw(x, y):
            save_figure(plot_sweep([(x, y, "x", "-")], "x (m)", "t"), Path(tmp) / "f.png")

        t = time.perf_counter()
        keep = extreme_rows(s.omega_rad_s, {k: s[k] for k in NUMERIC_COLUMNS}, 0.0, 471.24)
        dec = time.perf_counter() - t
        drawn = best_time(lambda: draw(s.omega_rad_s[keep], s["x_amp_m"][keep]), 2)
        raw = best_time(lambda: draw(s.omega_rad_s, s["x_amp_m"]), 1)
    return [
        {
            "benchmark": "sweep_figure.decimated",
            "unit": "s",
            "value": dec + drawn,
            "note": f"{n:.0e} speeds: decimation of all 10 columns ({dec:.2f} s, {keep.size} "
            "rows kept) + one figure drawn and saved; goal well under 1 s",
        },
        {
            "benchmark": "sweep_figure.ref_raw",
            "unit": "s",
            "value": raw,
            "note": "reference: the same figure from every point",
        },
    ]


def run(big: bool = True) -> list[dict]:
    """Rows ``{benchmark, value, unit, note}`` for ``benchmarks/run_all.py``."""
    rows = kernel_rows() + writer_rows() + figure_rows()
    with tempfile.TemporaryDirectory() as tmp:
        rows += study_rows(Path(tmp), big)
    return rows


def main() -> None:
    for r in run(big="--small" not in sys.argv):
        print(f"{r['benchmark']:<45} {r['value']:>12.4g} {r['unit']:<9} {r['note']}")


if __name__ == "__main__":
    main()

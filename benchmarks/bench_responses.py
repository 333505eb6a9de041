"""Benchmark (not a test): sweep throughput and the run time of each response study.

Run from the repository root::

    .venv/bin/python benchmarks/bench_responses.py

Reports speeds per second of :func:`casadi_model.sweep.modal_sweep` for one million speeds
(first harmonic, and harmonics 1 and 2), of the mapped CasADi response Function
(:func:`casadi_model.sweep.casadi_sweep`, the cross-check path) for 1e5 speeds, and the wall
time of ``casadi-model run`` for each study (a fresh process, imports included).
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from casadi_model.loader import load_pump
from casadi_model.sweep import casadi_sweep, modal_sweep

ROOT = Path(__file__).parents[1]
STUDIES = ("response_baseline", "time_history", "sweep_baseline", "sweep_conditions", "table2")


def throughput(fn, n: int, repeat: int = 3) -> float:
    """Best speeds per second of ``fn(speeds)`` over ``repeat`` runs."""
    w = np.linspace(0.0, 471.24, n)
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn(w)
        best = min(best, time.perf_counter() - t)
    return n / best


def study_time(name: str) -> float:
    """Wall time (s) of ``casadi-model run studies/<name>.yaml`` into a temporary folder."""
    cli = Path(sys.executable).with_name("casadi-model")
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        subprocess.run([str(cli), "run", f"studies/{name}.yaml", "--out", f"{tmp}/{name}"],
                       cwd=ROOT, check=True, capture_output=True)
        return time.perf_counter() - t


def run() -> list[dict]:
    """Sweep-throughput rows ``{benchmark, value, unit, note}`` for ``benchmarks/run_all.py``.

    (Study run times are timed by ``run_all.py`` itself for every study.)
    """
    pump = load_pump(ROOT / "studies" / "pumps" / "baseline.yaml")
    two = pump.with_excitation(harmonics=(1, 2))
    return [
        {"benchmark": "sweep_throughput.modal_h1", "unit": "speeds/s",
         "value": throughput(lambda w: modal_sweep(pump, w), 1_000_000),
         "note": "modal superposition, 1e6 speeds, harmonics [1], best of 3"},
        {"benchmark": "sweep_throughput.modal_h12", "unit": "speeds/s",
         "value": throughput(lambda w: modal_sweep(two, w), 1_000_000),
         "note": "modal superposition, 1e6 speeds, harmonics [1, 2], best of 3"},
        {"benchmark": "sweep_throughput.casadi_map_h1", "unit": "speeds/s",
         "value": throughput(lambda w: casadi_sweep(pump, w), 100_000, repeat=1),
         "note": "mapped CasADi Function (cross-check path), 1e5 speeds, harmonics [1]"},
    ]


def main() -> None:
    pump = load_pump(ROOT / "studies" / "pumps" / "baseline.yaml")
    two = pump.with_excitation(harmonics=(1, 2))
    print("sweep throughput (speeds/s)")
    print(f"  modal superposition, 1e6 speeds, harmonics [1]:    "
          f"{throughput(lambda w: modal_sweep(pump, w), 1_000_000):12.0f}")
    print(f"  modal superposition, 1e6 speeds, harmonics [1, 2]: "
          f"{throughput(lambda w: modal_sweep(two, w), 1_000_000):12.0f}")
    print(f"  mapped CasADi Function, 1e5 speeds, harmonics [1]: "
          f"{throughput(lambda w: casadi_sweep(pump, w), 100_000, repeat=1):12.0f}")
    print("study run times (s, fresh process)")
    for name in STUDIES:
        print(f"  {name:20s} {study_time(name):6.2f}")


if __name__ == "__main__":
    main()

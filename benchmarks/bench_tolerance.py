"""Benchmark: one million tolerance samples (modal analysis + transmitted force over 41 speeds).

* ``tolerance_1e6_in_process``: the whole pipeline of ``kind: tolerance`` (sampling, the model's
  mapped CasADi Functions, batched eigen-analysis, MAC tracking, transmitted force over 41
  speeds, energies, resonance risk) over 1e6 samples of the tolerance_baseline scatter, one
  process, chunks of 16384 (nothing written);
* ``tolerance_1e6_two_workers``: the same on two local worker processes (``--workers 2``);
* ``tolerance_numpy_loop_1e6_extrapolated``: a plain per-sample numpy loop (scipy.linalg.eigh
  of (K, M), then ``numpy.linalg.solve`` at each of the 41 speeds and the force norm) over
  ``LOOP_SAMPLES`` samples, extrapolated to 1e6 (K and M of the samples from the same mapped
  Function, not timed).

Run: ``.venv/bin/python benchmarks/bench_tolerance.py`` (prints the rows); ``make bench``
collects ``run()``.
"""

from __future__ import annotations

import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import scipy.linalg

from casadi_model.engine import Execution, map_chunks
from casadi_model.loader import load_study
from casadi_model.studies.tolerance import plan_of
from casadi_model.sweep import force_of_speed
from casadi_model.tolerance import evaluate_chunk, point_values

ROOT = Path(__file__).resolve().parents[1]
SAMPLES = 1_000_000
CHUNK = 16384
LOOP_SAMPLES = 2000


def million_plan():
    """The tolerance_baseline scatter, plain Sobol sampling of 1e6 samples, 41 speeds."""
    study = load_study(ROOT / "studies" / "tolerance_baseline.yaml")
    settings = {**study.settings, "samples": SAMPLES, "sobol_indices": False,
                "execution": {"chunk_size": CHUNK}}
    return plan_of(replace(study, settings=settings))


def pipeline_seconds(plan, execution: Execution) -> float:
    """Wall time of every chunk through the engine (results consumed, not kept)."""
    start = time.perf_counter()
    rows = 0
    for frame in map_chunks(evaluate_chunk, plan, plan.chunks, execution):
        rows += len(frame)
    assert rows == plan.evaluations
    return time.perf_counter() - start


def numpy_loop_seconds(plan, n: int) -> float:
    """Per-sample scipy eigh and per-speed solves for ``n`` samples (seconds)."""
    ref = plan.reference
    u = plan.unit(0)[:n]
    P = np.repeat(ref.nominal_p[None], n, axis=0)
    P[:, list(plan.spec.indices)] = plan.spec.values(u)
    pv = point_values(ref.n_springs, ref.harmonics, P)
    f1, _ = force_of_speed(ref.n_springs, ref.harmonics).map(ref.speeds.size)(
        np.repeat(ref.nominal_p[None], ref.speeds.size, axis=0).T, ref.speeds[None])
    F = np.asarray(f1).T
    start = time.perf_counter()
    for M, K in zip(pv["M"], pv["K"]):
        scipy.linalg.eigh(K, M)
        worst = 0.0
        for w, f in zip(ref.speeds, F):
            T = K @ np.linalg.solve(K - w**2 * M, f)
            worst = max(worst, float(np.linalg.norm(T[:3])))
    return time.perf_counter() - start


def run() -> list[dict]:
    """The benchmark rows (``benchmark, value, unit, note``)."""
    plan = million_plan()
    evaluate_chunk(plan, 0)  # build the mapped Functions once (as every long run does)
    one = pipeline_seconds(plan, Execution())
    two = pipeline_seconds(plan, Execution(workers=2))
    loop = numpy_loop_seconds(plan, LOOP_SAMPLES) * SAMPLES / LOOP_SAMPLES
    note = (f"{SAMPLES} samples, {plan.spec.dimension} scattered factors, "
            f"{plan.reference.speeds.size} speeds, chunks of {CHUNK}")
    return [
        {"benchmark": "tolerance_1e6_in_process", "value": round(one, 2), "unit": "s",
         "note": note},
        {"benchmark": "tolerance_1e6_two_workers", "value": round(two, 2), "unit": "s",
         "note": note + "; 2 local processes (spawned, imports included)"},
        {"benchmark": "tolerance_numpy_loop_1e6_extrapolated", "value": round(loop, 1),
         "unit": "s", "note": f"plain per-sample scipy eigh + 41 solves, {LOOP_SAMPLES} samples "
         "timed and extrapolated"},
        {"benchmark": "tolerance_speedup_two_workers_vs_loop", "value": round(loop / two, 1),
         "unit": "x", "note": ""},
    ]


if __name__ == "__main__":
    for r in run():
        print(f"{r['benchmark']:42s} {r['value']:>10} {r['unit']:3s} {r['note']}")

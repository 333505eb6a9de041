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

import resource
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import scipy.linalg

from casadi_model.engine import Execution, map_chunks
from casadi_model.loader import load_study
from casadi_model.studies.tolerance import plan_from
from casadi_model.sweeps import force_of_speed
from casadi_model.tolerance import evaluate_chunk, point_values

ROOT = Path(__file__).resolve().parents[1]
SAMPLES = 1_000_000
CHUNK = 16384
LOOP_SAMPLES = 2000


def million_plan():
    """The tolerance_baseline scatter, plain Sobol sampling of 1e6 samples, 41 speeds."""
    study = load_study(ROOT / "studies" / "tolerance_baseline.yaml")
    settings = {
        **study.settings,
        "samples": SAMPLES,
        "sobol_indices": False,
        "execution": {"chunk_size": CHUNK},
    }
    return plan_from(replace(study, settings=settings))


def cpu_seconds() -> float:
    """CPU time of this process and its finished children (user + system)."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def pipeline_seconds(plan, execution: Execution) -> tuple[float, float]:
    """``(wall, cpu)`` seconds of every chunk through the engine (results consumed, not kept);
    the CPU time does not depend on how busy the machine is."""
    start, cpu = time.perf_counter(), cpu_seconds()
    rows = 0
    for frame in map_chunks(evaluate_chunk, plan, plan.chunks, execution):
        rows += len(frame)
    if rows != plan.evaluations:
        raise RuntimeError(f"{rows} rows for {plan.evaluations} evaluations")
    return time.perf_counter() - start, cpu_seconds() - cpu


def numpy_loop_seconds(plan, n: int) -> float:
    """CPU seconds of per-sample scipy eigh and per-speed solves for ``n`` samples."""
    ref = plan.reference
    u = plan.unit(0)[:n]
    P = np.repeat(ref.nominal_p[None], n, axis=0)
    P[:, list(plan.spec.indices)] = plan.spec.values(u)
    pv = point_values(ref.key, P)
    f1, _ = force_of_speed(ref.key).map(ref.speeds.size)(
        np.repeat(ref.nominal_p[None], ref.speeds.size, axis=0).T, ref.speeds[None]
    )
    F = np.asarray(f1).T
    start = time.process_time()
    for M, K in zip(pv["M"], pv["K"]):
        scipy.linalg.eigh(K, M)
        worst = 0.0
        for w, f in zip(ref.speeds, F):
            T = K @ np.linalg.solve(K - w**2 * M, f)
            worst = max(worst, float(np.linalg.norm(T[:3])))
    return time.process_time() - start


def run() -> list[dict]:
    """The benchmark rows (``benchmark, value, unit, note``)."""
    plan = million_plan()
    evaluate_chunk(plan, 0)  # build the mapped Functions once (as every long run does)
    one, one_cpu = pipeline_seconds(plan, Execution())
    two, two_cpu = pipeline_seconds(plan, Execution(workers=2))
    loop = numpy_loop_seconds(plan, LOOP_SAMPLES) * SAMPLES / LOOP_SAMPLES
    note = (
        f"{SAMPLES} samples, {plan.spec.dimension} scattered factors, "
        f"{plan.reference.speeds.size} speeds, chunks of {CHUNK}"
    )
    return [
        {
            "benchmark": "tolerance_1e6_in_process",
            "value": round(one, 2),
            "unit": "s",
            "note": note,
        },
        {
            "benchmark": "tolerance_1e6_in_process_cpu",
            "value": round(one_cpu, 2),
            "unit": "s",
            "note": "CPU seconds of the in-process run (independent of other load)",
        },
        {
            "benchmark": "tolerance_1e6_two_workers_cpu",
            "value": round(two_cpu, 2),
            "unit": "s",
            "note": "CPU seconds of both workers and the parent",
        },
        {
            "benchmark": "tolerance_1e6_two_workers",
            "value": round(two, 2),
            "unit": "s",
            "note": note + "; 2 local processes (spawned, imports included)",
        },
        {
            "benchmark": "tolerance_numpy_loop_1e6_extrapolated",
            "value": round(loop, 1),
            "unit": "s",
            "note": f"CPU seconds of a plain per-sample scipy eigh + 41 solves, {LOOP_SAMPLES} "
            "samples timed and extrapolated",
        },
        {
            "benchmark": "tolerance_speedup_cpu_vs_loop",
            "value": round(loop / one_cpu, 1),
            "unit": "x",
            "note": "numpy loop CPU time over the batched pipeline's CPU time",
        },
    ]


if __name__ == "__main__":
    for r in run():
        print(f"{r['benchmark']:42s} {r['value']:>10} {r['unit']:3s} {r['note']}")

"""Benchmark (not a test): the 3 s start-stop transient of the baseline pump.

Run from the repository root::

    .venv/bin/python benchmarks/bench_transient.py

Goal: a 3 s start-stop transient (0 -> 361 rad/s in 0.3 s, 1.2 s at speed,
coast-down in 1.5 s; about 170 crank cycles at 57 Hz) in <= 1 s of integration. Rows:

* ``transient.integrate_3s.<method>``: CVODES integration only (integrators built beforehand),
  20000 output samples in the package's fixed segments, tolerances 1e-12 / 1e-15 (Adams with
  functional iteration, the package's default; BDF with Newton, CVODES's default, for comparison), exact force, undamped and 2 %;
* ``transient.one_call_3s``: the same as one CVODES call over the whole grid (no segments,
  so no progress bar), to show what the segments cost;
* ``transient.angle_state_3s``: the crank angle as a 13th state (``theta' = Omega(t)``)
  instead of its closed form, one CVODES call (Adams), to compare with ``one_call_3s``;
* ``transient.build``: building the integrators of one run (SX graph -> CVODES);
* ``transient.end_to_end_3s``: :func:`casadi_model.transient.transient` as the study calls it
  (integrators, integration, clearance and transmitted force, crossings);
* ``transient.optimise_clearance``: ``studies/opt_clearance.yaml`` end to end as the CLI runs
  it (settings, the NLP with the clearance during start and stop, the reference solve, the
  dense CVODES re-simulation and bound tightening, the sag price re-solve, tables and notes);
  goal <= 30 s on 2 cores. One run (not best of three).
"""

from __future__ import annotations

import time
from pathlib import Path

import casadi as ca
import numpy as np

from casadi_model.assembly import parameter_vector
from casadi_model.loader import load_pump
from casadi_model.response import modal_damping_matrix, modal_of
from casadi_model.transient import (
    CHUNKS,
    CVODES_OPTIONS,
    ClearancePoint,
    SpeedProfile,
    equations_of_motion,
    initial_state,
    integrator_for,
    profile_exprs,
    transient,
    transient_model_for,
)

ROOT = Path(__file__).parents[1]
PROFILE = SpeedProfile((0.0, 0.3, 1.5, 3.0), (0.0, 361.0, 361.0, 0.0))
SAMPLES = 20000
POINTS = (
    ClearancePoint("motor_top", (0.0, 0.0, 0.09), "radial_xy", 0.006),
    ClearancePoint("crankcase_side", (0.08, 0.0, 0.0), (1.0, 0.0, 0.0), 0.005),
)
METHODS = {
    "adams": {},
    "bdf": {"linear_multistep_method": "bdf", "nonlinear_solver_iteration": "newton"},
}


def best_of(fn, repeat: int = 3) -> float:
    """Smallest wall time (s) of ``repeat`` calls."""
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def setup(pump, zeta: float):
    """``(model, params, z0, t)`` of the benchmark transient."""
    tm = transient_model_for(pump, PROFILE)
    C = modal_damping_matrix(modal_of(pump), zeta)
    p = parameter_vector(pump)
    static = np.linalg.solve(*_k_and_fg(tm, p))
    params = np.concatenate([p, PROFILE.parameters(), C.ravel(order="F")])
    t = np.linspace(PROFILE.t_s[0], PROFILE.t_s[-1], SAMPLES)
    return tm, params, initial_state(static, "static"), t


def _k_and_fg(tm, p):
    m = tm.model
    return m.evaluate("stiffness_matrix", p), m.evaluate("gravity_force", p).ravel()


def segmented(tm, params, z0, t, options):
    """Integrators built, and a function integrating the segments with them."""
    n = t.size
    size = max(1, -(-(n - 1) // CHUNKS))
    dt = (t[-1] - t[0]) / (n - 1)
    starts = list(range(0, n - 1, size))
    funcs = {
        k: integrator_for(tm, dt * np.arange(k + 1), options=options)
        for k in {min(size, n - 1 - s) for s in starts}
    }

    def run():
        z = z0
        for s in starts:
            k = min(size, n - 1 - s)
            z = np.asarray(funcs[k](x0=z, p=np.concatenate([params, [t[s]]]))["xf"])[:, -1]
        return z

    return run


def angle_state_integrator(tm, t):
    """One CVODES call with the crank angle as a state (the alternative to its closed form)."""
    theta = ca.SX.sym("theta")
    _, omega, alpha = profile_exprs(tm.t, tm.t_k, tm.w_k)
    rhs, _ = equations_of_motion(tm.model, tm.z, theta, omega, alpha, tm.C, tm.force)
    dae = {
        "x": ca.vertcat(tm.z, theta),
        "t": tm.t,
        "p": tm.parameter_symbol(),
        "ode": ca.vertcat(rhs, omega),
    }
    opts = {"reltol": 1e-12, "abstol": 1e-15, "max_num_steps": 10_000_000, **CVODES_OPTIONS}
    return ca.integrator("angle_state", "cvodes", dae, float(t[0]), [float(v) for v in t[1:]], opts)


def run() -> list[dict]:
    """The benchmark rows (``benchmark, value, unit, note``)."""
    pump = load_pump(ROOT / "studies" / "pumps" / "baseline.yaml")
    rows = []
    for zeta in (0.0, 0.02):
        tm, params, z0, t = setup(pump, zeta)
        for name, options in METHODS.items():
            go = segmented(tm, params, z0, t, options)
            rows.append(
                {
                    "benchmark": f"transient.integrate_3s.{name}.zeta{zeta:g}",
                    "value": best_of(go),
                    "unit": "s",
                    "note": f"CVODES {name}, {SAMPLES} samples in {CHUNKS} segments, "
                    "reltol 1e-12, abstol 1e-15; goal <= 1 s",
                }
            )
        one = integrator_for(tm, t - t[0])
        p_one = np.concatenate([params, [0.0]])
        rows.append(
            {
                "benchmark": f"transient.one_call_3s.zeta{zeta:g}",
                "value": best_of(lambda f=one, z=z0, q=p_one: f(x0=z, p=q)),
                "unit": "s",
                "note": "CVODES adams, one call over the whole grid",
            }
        )
        ang = angle_state_integrator(tm, t)
        z_ang = np.concatenate([z0, [0.0]])
        rows.append(
            {
                "benchmark": f"transient.angle_state_3s.zeta{zeta:g}",
                "value": best_of(lambda f=ang, z=z_ang, q=p_one: f(x0=z, p=q)),
                "unit": "s",
                "note": "crank angle as a state, one CVODES call (adams)",
            }
        )
    tm, params, z0, t = setup(pump, 0.0)
    rows.append(
        {
            "benchmark": "transient.build",
            "value": best_of(lambda: segmented(tm, params, z0, t, {})),
            "unit": "s",
            "note": "building the segment integrators of one run",
        }
    )
    rows.append(
        {
            "benchmark": "transient.end_to_end_3s",
            "value": best_of(lambda: transient(pump, PROFILE, SAMPLES, 0.02, clearance=POINTS)),
            "unit": "s",
            "note": "transient(): integrators, integration, post-processing",
        }
    )
    rows.append(optimise_clearance_row())
    return rows


def optimise_clearance_row() -> dict:
    """``studies/opt_clearance.yaml`` end to end (one run, verification included)."""
    from casadi_model.loader import load_study
    from casadi_model.studies import run_study

    t = time.perf_counter()
    result = run_study(load_study(ROOT / "studies" / "opt_clearance.yaml"))
    elapsed = time.perf_counter() - t
    holds = result.summary.get("transient", {}).get("holds")
    return {
        "benchmark": "transient.optimise_clearance",
        "value": elapsed,
        "unit": "s",
        "note": f"opt_clearance end to end (exit {result.exit_status}, clearance holds: "
        f"{holds}); goal <= 30 s on 2 cores",
    }


if __name__ == "__main__":
    for r in run():
        print(f"{r['benchmark']:40s} {r['value']:8.3f} {r['unit']}  {r['note']}")

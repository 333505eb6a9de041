"""Benchmark: the robust (sample-average) design of studies/opt_robust.yaml, IPOPT against SLSQP.

* ``ipopt``: :func:`casadi_model.optimise.robust.build_robust` (64 samples x 11 speeds mapped in
  one NLP, exact gradients, limited-memory Hessian: the package default), the wall time of the
  IPOPT call (median of ``REPEATS``), and the NLP build time; ``ipopt_exact_hessian`` the same
  with IPOPT's exact Hessian through the maps;
* ``slsqp_fd``: scipy SLSQP with finite-difference gradients on a PLAIN NUMPY PORT of the robust
  objective (batched over the samples with ``numpy.linalg.solve`` on stacks: the fair port a
  user would write), with the sag limit as an SLSQP inequality, variables scaled to [0, 1]. The
  port is checked against :meth:`RobustProblem.evaluate` at the pump's point.

Run: ``.venv/bin/python benchmarks/bench_robust.py`` (one row per measurement).
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np
import scipy.optimize

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_optimise import numpy_spring_block

from casadi_model.assembly import parameter_layout
from casadi_model.loader import load_study
from casadi_model.optimise.robust import build_robust
from casadi_model.optimise.settings import settings_from

REPEATS = 3


def numpy_robust(prob):
    """``z -> (mean + k sd of the band-mean transmitted force, sag_m)`` in numpy (benchmark)."""
    pump, layout = prob.pump, parameter_layout(prob.pump)
    R, D = prob.R, prob.D
    e, speeds, k = pump.excitation, np.asarray(prob.speeds), prob.objective.robust.k
    names = ("kxx", "kyy", "kzz", "ktx", "kty", "ktz", "rx", "ry", "rz")
    idx = [[layout.spring_index(i, n) for n in names] for i in range(len(pump.springs))]
    i_m, i_iyy = layout.index("mass.m"), layout.index("mass.Iyy")
    d = np.array([1, 0, 0, 0, -e.cylinder_offset, 0])

    def mass(m, iyy):
        mp = pump.mass
        M = np.diag([m, m, m, 0, 0, 0]).astype(float)
        M[3:, 3:] = [
            [mp.Ixx, -mp.Ixy, -mp.Ixz],
            [-mp.Ixy, iyy, -mp.Iyz],
            [-mp.Ixz, -mp.Iyz, mp.Izz],
        ]
        return M

    def f(z):
        p = prob.full_parameters(z)  # the design map (numbers only)
        P = p[None, :] * R + D
        K = np.zeros((P.shape[0], 6, 6))
        for s in range(P.shape[0]):
            K[s] = sum(numpy_spring_block(P[s, ix[:6]], P[s, ix[6:]]) for ix in idx)
        M = np.stack([mass(P[s, i_m], P[s, i_iyy]) for s in range(P.shape[0])])
        force = np.zeros(P.shape[0])
        for w in speeds:
            rhs = np.repeat(
                (e.reciprocating_mass * e.crank_radius * w**2 * d)[None, :, None],
                P.shape[0],
                axis=0,
            )
            X = np.linalg.solve(K - w**2 * M, rhs)
            force += np.linalg.norm((K @ X)[:, :3, 0], axis=1) / speeds.size
        Kd = sum(numpy_spring_block(p[ix[:6]], p[ix[6:]]) for ix in idx)
        sag = -np.linalg.solve(Kd, [0, 0, -pump.mass.m * pump.gravity, 0, 0, 0])[2]
        return force.mean() + k * force.std(ddof=1), sag

    return f


def run() -> list[dict]:
    """Rows ``{benchmark, value, unit, note}``."""
    study = load_study(ROOT / "studies" / "opt_robust.yaml")
    st = settings_from(study)
    t0 = time.perf_counter()
    prob = build_robust(study.pump, st.variables, st.objective, st.resonance, st.sag)
    build = time.perf_counter() - t0
    try:
        sols = [prob.solve() for _ in range(REPEATS)]
        t_ip = statistics.median(s.solve_time_s for s in sols)
        exact = build_robust(
            study.pump,
            st.variables,
            st.objective,
            st.resonance,
            st.sag,
            {"hessian_approximation": "exact"},
        )
        try:
            ex = [exact.solve() for _ in range(REPEATS)]
        finally:
            exact.close()
        t_ex, ex_its = statistics.median(s.solve_time_s for s in ex), ex[-1].iterations
        f = numpy_robust(prob)
        port_err = abs(f(prob.z0)[0] - prob.evaluate(prob.z0[:, None])[0]) / prob.f_scale
        assert port_err < 1e-9, f"numpy port disagrees with the CasADi model: {port_err:g}"
        sag_max = st.sag.max_sag_m
        cons = [{"type": "ineq", "fun": lambda z: np.array([1.0 - f(z)[1] / sag_max])}]
        times, res = [], None
        for _ in range(REPEATS):
            t0 = time.perf_counter()
            res = scipy.optimize.minimize(
                lambda z: f(z)[0] / prob.f_scale,
                prob.z0,
                method="SLSQP",
                bounds=[(0.0, 1.0)] * prob.n,
                constraints=cons,
                options={"ftol": 1e-12, "maxiter": 1000},
            )
            times.append(time.perf_counter() - t0)
        t_fd = statistics.median(times)
        obj_fd = float(prob.evaluate(np.clip(res.x, 0, 1)[:, None])[0])
        n = prob.objective.robust.samples
        note = f"{n} samples x {len(prob.speeds)} speeds"
        return [
            {"benchmark": "robust: IPOPT build", "value": build, "unit": "s", "note": note},
            {
                "benchmark": "robust: ipopt solve time",
                "value": t_ip,
                "unit": "s",
                "note": f"median of {REPEATS}; {sols[-1].iterations} iterations, limited-memory "
                "Hessian",
            },
            {
                "benchmark": "robust: ipopt_exact_hessian solve time",
                "value": t_ex,
                "unit": "s",
                "note": f"median of {REPEATS}; {ex_its} iterations, exact Hessian",
            },
            {
                "benchmark": "robust: ipopt objective",
                "value": sols[-1].objective,
                "unit": "N",
                "note": prob.objective.describe(),
            },
            {
                "benchmark": "robust: slsqp_fd solve time",
                "value": t_fd,
                "unit": "s",
                "note": f"median of {REPEATS}; {res.nit} iterations, {res.nfev} objective "
                "evaluations (numpy port, batched over samples)",
            },
            {
                "benchmark": "robust: slsqp_fd objective",
                "value": obj_fd,
                "unit": "N",
                "note": f"success {res.success}: {res.message}",
            },
            {
                "benchmark": "robust: slsqp_fd / ipopt time ratio",
                "value": t_fd / t_ip,
                "unit": "x",
                "note": "> 1: IPOPT faster",
            },
            {
                "benchmark": "robust: slsqp_fd objective rel. diff vs ipopt",
                "value": (obj_fd - sols[-1].objective) / abs(sols[-1].objective),
                "unit": "",
                "note": "> 0: IPOPT better",
            },
        ]
    finally:
        prob.close()


if __name__ == "__main__":
    for r in run():
        print(f"{r['benchmark']:<48} {r['value']:>12.6g} {r['unit']:<3} {r['note']}")

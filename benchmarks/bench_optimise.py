"""Benchmark: IPOPT on the symbolic model against scipy SLSQP, on the same objectives.

Three solvers per case, side by side in one run (times are medians of ``REPEATS`` solves
from the pump's point, on this machine):

* ``ipopt``: :func:`casadi_model.optimise.build_problem` (exact Hessian, options of
  :data:`casadi_model.optimise.IPOPT_OPTIONS`, the default formulation: lifted up to 64
  speeds), the wall time of the IPOPT call; ``ipopt_condensed`` the condensed formulation;
  ``ipopt_lbfgs`` the same with a limited-memory Hessian; ``sqpmethod`` the package's lighter
  solver for tiny problems (CasADi SQP + qrqp, ``method="sqpmethod"``);
* ``slsqp_fd``: SLSQP with finite-difference gradients on a PLAIN NUMPY PORT of the model, as a
  user porting fmincon would write it (the only numpy copy of the physics besides the scipy
  cross-check; it is checked against the CasADi Function at the pump's point). Variables are
  scaled to [0, 1] as for IPOPT, which favours SLSQP;
* ``slsqp_exact``: SLSQP on the CasADi objective Function with its exact AD gradient.

Cases: the paper's two optimisations, and speed-band studies (mean transmitted force over
21 and 300 speeds of 2800-3600 rpm, five rigidities). ``optimise.<case>`` rows put IPOPT's
speed-up over ``slsqp_fd`` beside its goal (``GOALS``); ``optimise.verification_grid.<study>``
rows time the budgeted proof grid of each ``opt_*`` study (goal <= 1 s).

Run: ``.venv/bin/python benchmarks/bench_optimise.py`` (prints one row per measurement).
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path

import numpy as np
import scipy.optimize

from casadi_model.loader import load_pump
from casadi_model.optimise import Objective, Variable, build_problem

ROOT = Path(__file__).resolve().parents[1]
REPEATS = 5
STIFFNESS = [
    ("kxx", 10000, 50000),
    ("kyy", 10000, 50000),
    ("kzz", 3700, 18700),
    ("ktx", 0.5, 5.0),
    ("kty", 0.5, 5.0),
]


# ---------------------------------------------------------------- plain numpy port (benchmark only)


def numpy_spring_block(k, r):
    """Eq. 8 of the paper for one spring, hand-written in numpy (benchmark copy)."""
    kxx, kyy, kzz, ktx, kty, ktz = k
    rx, ry, rz = r
    return np.array(
        [
            [kxx, 0, 0, 0, rz * kxx, -ry * kxx],
            [0, kyy, 0, -rz * kyy, 0, rx * kyy],
            [0, 0, kzz, ry * kzz, -rx * kzz, 0],
            [
                0,
                -rz * kyy,
                ry * kzz,
                ktx + ry**2 * kzz + rz**2 * kyy,
                -rx * ry * kzz,
                -rx * rz * kyy,
            ],
            [
                rz * kxx,
                0,
                -rx * kzz,
                -rx * ry * kzz,
                kty + rz**2 * kxx + rx**2 * kzz,
                -ry * rz * kxx,
            ],
            [
                -ry * kxx,
                rx * kyy,
                0,
                -rx * rz * kyy,
                -ry * rz * kxx,
                ktz + ry**2 * kxx + rx**2 * kyy,
            ],
        ]
    )


def numpy_objective(pump, quantity, speeds):
    """A numpy port: springs -> K, M, forces -> paper energy or transmitted force (benchmark)."""
    m = pump.mass
    M = np.diag([m.m, m.m, m.m, 0, 0, 0]).astype(float)
    M[3:, 3:] = [[m.Ixx, -m.Ixy, -m.Ixz], [-m.Ixy, m.Iyy, -m.Iyz], [-m.Ixz, -m.Iyz, m.Izz]]
    e = pump.excitation
    Fg = np.array([0, 0, -m.m * pump.gravity, 0, 0, 0])
    d = np.array([1, 0, 0, 0, -e.cylinder_offset, 0])

    def f(springs):
        K = sum(numpy_spring_block(k, r) for k, r in springs)
        xs = np.linalg.solve(K, Fg)
        vals = []
        for w in speeds:
            X = np.linalg.solve(K - w**2 * M, e.reciprocating_mass * e.crank_radius * w**2 * d)
            if quantity == "paper_total_J":
                x = xs + X
                vals.append(w**2 / 2 * x @ M @ x + 0.5 * x @ K @ x)
            else:
                vals.append(np.linalg.norm((K @ X)[:3]))
        return float(np.mean(vals))

    return f


def numpy_case_function(pump, variables, quantity, speeds):
    """``z -> objective`` on the numpy port for spring-parameter variables."""
    f = numpy_objective(pump, quantity, speeds)
    keys = ("kxx", "kyy", "kzz", "ktx", "kty", "ktz")
    base = [(list(s.rigidity.as_tuple()), list(s.position)) for s in pump.springs]

    def fz(z):
        springs = [(list(k), list(r)) for k, r in base]
        for v, zj in zip(variables, z):
            val = v.lower + zj * (v.upper - v.lower)
            for i in pump.select(v.target):
                if v.parameter in keys:
                    springs[i][0][keys.index(v.parameter)] = val
                else:
                    springs[i][1]["xyz".index(v.parameter[1])] = val
        return f(springs)

    return fz


# ---------------------------------------------------------------- the runs


def _median_time(fn):
    times, out = [], None
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def bench_case(name, pump, variables, objective):
    rows = []
    t0 = time.perf_counter()
    prob = build_problem(pump, variables, objective)
    build = time.perf_counter() - t0
    try:
        sols = [prob.solve() for _ in range(REPEATS)]
        t_ip = statistics.median(s.solve_time_s for s in sols)
        sol = sols[-1]
        speeds = objective.speeds or (pump.excitation.speed,)
        fz = numpy_case_function(pump, variables, objective.quantity, speeds)
        port_err = abs(fz(prob.z0) - prob.evaluate(prob.z0[:, None])[0]) / prob.f_scale
        assert port_err < 1e-9, f"numpy port disagrees with the CasADi model: {port_err:g}"
        bounds = [(0.0, 1.0)] * len(variables)
        opts = {"ftol": 1e-12, "maxiter": 1000}
        t_fd, r_fd = _median_time(
            lambda: scipy.optimize.minimize(
                lambda z: fz(z) / prob.f_scale, prob.z0, method="SLSQP", bounds=bounds, options=opts
            )
        )
        q = prob.q()
        t_ex, r_ex = _median_time(
            lambda: scipy.optimize.minimize(
                lambda z: float(prob.objective_function(z, q)) / prob.f_scale,
                prob.z0,
                jac=lambda z: np.asarray(prob.grad_z_function(z, q)).ravel() / prob.f_scale,
                method="SLSQP",
                bounds=bounds,
                options=opts,
            )
        )
        lb = build_problem(
            pump, variables, objective, ipopt={"hessian_approximation": "limited-memory"}
        )
        try:
            lsols = [lb.solve() for _ in range(REPEATS)]
        finally:
            lb.close()
        cb = build_problem(pump, variables, objective, formulation="condensed")
        try:
            csols = [cb.solve() for _ in range(REPEATS)]
        finally:
            cb.close()
        sq = build_problem(pump, variables, objective, method="sqpmethod")
        try:
            ssols = [sq.solve() for _ in range(REPEATS)]
        finally:
            sq.close()
        obj = {
            "ipopt": sol.objective,
            "ipopt_condensed": csols[-1].objective,
            "ipopt_lbfgs": lsols[-1].objective,
            "sqpmethod": ssols[-1].objective,
            "slsqp_fd": float(prob.evaluate(r_fd.x[:, None])[0]),
            "slsqp_exact": float(prob.evaluate(r_ex.x[:, None])[0]),
        }
        its = {
            "ipopt": sol.iterations,
            "ipopt_condensed": csols[-1].iterations,
            "ipopt_lbfgs": lsols[-1].iterations,
            "sqpmethod": ssols[-1].iterations,
            "slsqp_fd": r_fd.nit,
            "slsqp_exact": r_ex.nit,
        }
        tim = {
            "ipopt": t_ip,
            "ipopt_condensed": statistics.median(x.solve_time_s for x in csols),
            "ipopt_lbfgs": statistics.median(x.solve_time_s for x in lsols),
            "sqpmethod": statistics.median(x.solve_time_s for x in ssols),
            "slsqp_fd": t_fd,
            "slsqp_exact": t_ex,
        }
        nfev = {
            "ipopt": f"({prob.formulation}, the package default)",
            "ipopt_condensed": "(condensed: symbolic 6x6 solve in the objective)",
            "ipopt_lbfgs": "(limited-memory Hessian)",
            "sqpmethod": "(CasADi sqpmethod + qrqp, exact Hessian)",
            "slsqp_fd": f"{r_fd.nfev} objective evaluations",
            "slsqp_exact": f"{r_ex.nfev} objective evaluations",
        }
        rows.append(
            {
                "benchmark": f"{name}: IPOPT build",
                "value": build,
                "unit": "s",
                "note": f"NLP + nlpsol construction, {len(speeds)} speed(s)",
            }
        )
        for k in (
            "ipopt",
            "ipopt_condensed",
            "ipopt_lbfgs",
            "sqpmethod",
            "slsqp_fd",
            "slsqp_exact",
        ):
            rows.append(
                {
                    "benchmark": f"{name}: {k} solve time",
                    "value": tim[k],
                    "unit": "s",
                    "note": f"median of {REPEATS}; {its[k]} iterations {nfev[k]}".strip(),
                }
            )
            rows.append(
                {
                    "benchmark": f"{name}: {k} objective",
                    "value": obj[k],
                    "unit": "",
                    "note": objective.describe(),
                }
            )
        for k in ("ipopt_condensed", "ipopt_lbfgs", "sqpmethod", "slsqp_fd", "slsqp_exact"):
            rows.append(
                {
                    "benchmark": f"{name}: {k} / ipopt time ratio",
                    "value": tim[k] / tim["ipopt"],
                    "unit": "x",
                    "note": "> 1: IPOPT faster",
                }
            )
            rows.append(
                {
                    "benchmark": f"{name}: {k} objective rel. diff vs ipopt",
                    "value": (obj[k] - obj["ipopt"]) / abs(obj["ipopt"]),
                    "unit": "",
                    "note": "> 0: IPOPT better",
                }
            )
    finally:
        prob.close()
    return rows


GOALS = {
    "opt_stiffness": 1.0,
    "opt_position": 1.0,
    "band21_transmitted_mean": 10.0,
    "band300_transmitted_mean": 10.0,
}  # the goal: IPOPT's speed-up over SLSQP-FD (numpy port)


def goal_rows(rows) -> list[dict]:
    """``optimise.<case>: ipopt speed-up over slsqp_fd``: each ratio beside its goal."""
    out = []
    for name, goal in GOALS.items():
        t = {
            r["benchmark"].split(": ")[1][: -len(" solve time")]: r["value"]
            for r in rows
            if r["benchmark"].startswith(name + ":") and r["benchmark"].endswith("solve time")
        }
        if "ipopt" not in t:
            continue
        ratio = t["slsqp_fd"] / t["ipopt"]
        out.append(
            {
                "benchmark": f"optimise.{name}: ipopt speed-up over slsqp_fd",
                "value": ratio,
                "unit": "x",
                "note": (
                    f"ipopt {1e3 * t['ipopt']:.2f} ms vs slsqp_fd "
                    f"{1e3 * t['slsqp_fd']:.2f} ms (ipopt condensed "
                    f"{1e3 * t['ipopt_condensed']:.2f} ms), "
                    f"slsqp_exact {1e3 * t['slsqp_exact']:.2f} ms, sqpmethod "
                    f"{1e3 * t['sqpmethod']:.2f} ms; goal >= {goal:g}x: "
                    f"{'met' if ratio >= goal else 'NOT met'}"
                ),
            }
        )
    return out


def verification_rows() -> list[dict]:
    """Wall time of the budgeted proof grid of each ``opt_*`` study and of 4 and 5 variables
    over a 101-speed band (the examples: 21^4 x 101 = 19.6 M and 21^5 x 101 = 412 M
    evaluations unbudgeted, 62 s and killed at 120 s / 12.7 GB before)."""
    from casadi_model.loader import load_study
    from casadi_model.optimise.settings import settings_from
    from casadi_model.optimise.verify import grid_check, no_effect_variables

    cases = []
    for path in sorted((ROOT / "studies").glob("opt_*.yaml")):
        study = load_study(path)
        text = path.read_text(encoding="utf-8")
        if study.kind != "optimise" or "robust:" in text or "transient:" in text:
            continue  # spring_design, robust and clearance studies have proofs of their own
        st = settings_from(study)
        if not st.verification["grid_per_axis"]:
            continue  # the study asks for no grid
        cases.append(
            (
                path.stem,
                study.pump,
                st.variables,
                st.objective,
                st.resonance,
                st.sag,
                st.verification["grid_per_axis"],
                st.verification["budget"],
            )
        )
    base = load_pump(ROOT / "studies" / "pumps" / "baseline.yaml")
    band = tuple(np.linspace(293.2153, 376.9911, 101))
    free = [
        Variable("suspension", "kxx", 10000, 50000),
        Variable("suspension", "kzz", 3700, 18700),
        Variable("suspension", "kty", 0.5, 5.0),
        Variable("shockloop", "rx", -0.01, 0.01),
        Variable("shockloop", "ry", -0.01, 0.01),
    ]  # each with an effect
    worst = Objective("transmitted_force_N", band, "worst")
    cases.append(("4var_101speeds", base, free[:4], worst, None, None, 21, None))
    cases.append(("5var_101speeds", base, free, worst, None, None, 21, None))
    rows = []
    for name, pump, variables, objective, res, sag, per_axis, budget in cases:
        prob = build_problem(pump, variables, objective, res, sag)
        try:
            active = [j for j in range(prob.n) if j not in no_effect_variables(prob)]
            t0 = time.perf_counter()
            g = grid_check(prob, active, prob.z0, per_axis, budget)
            dt = time.perf_counter() - t0
        finally:
            prob.close()
        rows.append(
            {
                "benchmark": f"optimise.verification_grid.{name}",
                "value": dt,
                "unit": "s",
                "note": f"{g.plan.describe()}; goal <= 1 s: {'met' if dt <= 1.0 else 'NOT met'}",
            }
        )
    return rows


def run() -> list[dict]:
    """All benchmark rows ``{benchmark, value, unit, note}``."""
    base = load_pump(ROOT / "studies" / "pumps" / "baseline.yaml")
    opt2 = load_pump(ROOT / "studies" / "pumps" / "opt_position.yaml")
    stiff = [Variable("suspension", p, lo, hi) for p, lo, hi in STIFFNESS]
    pos = [Variable("shockloop", "rx", -0.01, 0.01), Variable("shockloop", "ry", -0.01, 0.01)]
    band21 = tuple(np.linspace(293.2153, 376.9911, 21))
    band = tuple(np.linspace(293.2153, 376.9911, 300))
    rows = []
    rows += bench_case("opt_stiffness", base, stiff, Objective("paper_total_J"))
    rows += bench_case("opt_position", opt2, pos, Objective("paper_total_J"))
    rows += bench_case(
        "band21_transmitted_mean", base, stiff, Objective("transmitted_force_N", band21, "mean")
    )
    rows += bench_case(
        "band300_transmitted_mean", base, stiff, Objective("transmitted_force_N", band, "mean")
    )
    rows += goal_rows(rows)
    rows += verification_rows()
    return rows


if __name__ == "__main__":
    for r in run():
        print(f"{r['benchmark']:<58} {r['value']:>12.6g} {r['unit']:<3} {r['note']}")

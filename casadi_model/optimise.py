"""Design optimisation of the pump with IPOPT on the symbolic model, and the proof of each optimum.

The NLP is built from the same CasADi SX Functions as every other analysis (the energy
Function of :mod:`casadi_model.energy` over the parameter vector ``p`` of
:mod:`casadi_model.assembly`); optimisation only chooses which entries of ``p`` are free.

Formulation (all in :func:`build_problem`)
------------------------------------------
* **Variables**: a :class:`Variable` sets one spring parameter (``kxx .. rz``) of every spring of
  a ``target`` (a spring name or group). The NLP works in scaled variables ``z`` in [0, 1]:
  ``value = lower + z (upper - lower)``. A rigidity variable may carry ``tie``: other rigidities
  of the same springs set to ``factor x value`` (e.g. a helical spring's ``Kxx = Kyy = (E/G)
  Kzz``); in the map ``p = keep * p_pump + S (lower + z span)`` a tie is one more row of the
  selection matrix ``S`` holding the factor, and the tied entries are no longer the pump's.
* **Objective**: one output of the energy Function (``paper_total_J``, ``cycle_mean_total_J``,
  ``transmitted_force_N``, ...) at one speed, or over a band of speeds (the speed entry of ``p``
  replaced column by column, evaluated with ``Function.map``): ``measure: mean`` averages,
  ``measure: worst`` minimises an epigraph variable ``t`` with ``f_k(z) <= t`` for every speed
  (smooth, unlike ``max``). The objective is divided by its value at the starting pump, so it
  is O(1).
* **Resonance avoidance** (:class:`ResonanceConstraint`): every natural frequency below
  ``omega_c`` (``side: below``) or above it (``side: above``) is ``c M - K`` (or ``K - c M``)
  positive definite with ``c = omega_c^2``. No eigenvalue enters the NLP: with
  ``W = diag(1 / sqrt(c M_ii))`` the dimensionless matrix ``A = W (c M - K) W`` is required to
  satisfy ``A - eps I = L diag(D) L^T`` with ``L`` unit lower-triangular (15 free variables)
  and pivots ``D >= 0`` (6 bounded variables), i.e. ``lambda_min(A) >= eps``: 21 polynomial equalities, a Cholesky (LDL^T) factor with
  slack. Unlike ``A = L L^T + eps I``, whose Jacobian loses rank when a pivot reaches zero, this
  form keeps full rank on the boundary (an active pivot is a simple bound). The result is
  checked afterwards by a full eigen-analysis.
* **Static sag limit** (:class:`SagConstraint`): ``-z_static / sag_max <= 1``.

IPOPT options (:data:`IPOPT_OPTIONS`): exact Hessian, ``tol = 1e-10`` on the scaled problem,
bounds honoured exactly (``bound_relax_factor = 0``, ``honor_original_bounds = yes``), our own
scaling (``nlp_scaling_method = none``), fixed variables removed (``make_parameter``), output
to a log file only. Bands of more than :data:`EXPAND_MAX_SPEEDS` speeds keep the mapped MX
graph (no SX expansion) and use a limited-memory Hessian, which the benchmark shows is faster.

Proof, not trust (:func:`verify`)
---------------------------------
* a dense grid over the box (variables with an effect only) -> best grid value against IPOPT;
* a multistart from Sobol points of the box;
* the KKT conditions checked *without* IPOPT's multipliers (:func:`kkt_residual`: non-negative
  least squares for the multipliers of the active set, residual in scaled variables);
* an independent ``scipy.optimize`` SLSQP solve of the same objective (the CasADi Function and its
  exact gradient; resonance through ``numpy.linalg.eigvalsh`` instead of the Cholesky form).

Examples
--------
>>> from pathlib import Path
>>> from casadi_model.loader import load_pump
>>> pump = load_pump(Path(__file__).parents[1] / "studies" / "pumps" / "baseline.yaml")
>>> v = Variable("suspension", "kzz", 3700.0, 18700.0)
>>> prob = build_problem(pump, [v], Objective("paper_total_J"))
>>> sol = prob.solve()
>>> sol.success, round(sol.values[0]), round(sol.objective, 4)
(True, 18700, 0.2454)
"""

from __future__ import annotations

import math
import os
import tempfile
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
import pandas as pd
import scipy.optimize
from scipy.stats import qmc

from .assembly import HEAD_PARAMETERS, model_for, parameter_layout, parameter_vector
from .pump import Pump, RIGIDITY_KEYS
from .energy import ENERGY_OUTPUTS, energy_function

ACTIVE_TOL = 1e-6
EXPAND_MAX_SPEEDS = 64
IPOPT_OPTIONS = {
    "ipopt.tol": 1e-10,
    "ipopt.acceptable_tol": 1e-8,
    "ipopt.constr_viol_tol": 1e-10,
    "ipopt.compl_inf_tol": 1e-12,
    "ipopt.dual_inf_tol": 1e-10,
    "ipopt.bound_relax_factor": 0.0,
    "ipopt.honor_original_bounds": "yes",
    "ipopt.nlp_scaling_method": "none",
    "ipopt.fixed_variable_treatment": "make_parameter",
    "ipopt.mu_strategy": "adaptive",
    "ipopt.max_iter": 500,
    "ipopt.print_level": 0,
    "ipopt.file_print_level": 5,
    "ipopt.sb": "yes",
    "print_time": False,
}

SQP_OPTIONS = {  # the lighter solver for tiny problems (benchmarks/bench_optimise.py)
    "qpsol": "qrqp",
    "qpsol_options": {"print_iter": False, "print_header": False, "print_info": False,
                      "error_on_fail": False},
    "convexify_strategy": "eigen-clip",
    "tol_pr": 1e-10,
    "tol_du": 1e-10,
    "max_iter": 500,
    "print_time": False,
    "print_iteration": False,
    "print_header": False,
    "print_status": False,
}


# ---------------------------------------------------------------------------- problem data


@dataclass(frozen=True)
class Variable:
    """One design variable: ``parameter`` of every spring of ``target`` in ``[lower, upper]``.

    Examples
    --------
    ``tie``: ``((parameter, factor), ...)``, rigidities of the same springs set to
    ``factor x value`` (only for a rigidity variable; factors > 0).

    >>> Variable("shockloop", "rx", -0.01, 0.01).name
    'shockloop.rx'
    >>> Variable("suspension", "kzz", 3700, 18700, tie=(("kxx", 2.6087),)).describe_tie()
    'kxx = 2.6087 x kzz'
    """

    target: str
    parameter: str
    lower: float
    upper: float
    tie: tuple = ()

    def __post_init__(self):
        keys = [t[0] for t in self.tie]
        if self.tie and self.parameter not in RIGIDITY_KEYS:
            raise ValueError(f"tie on {self.parameter!r}: only a rigidity variable can be tied")
        for par, factor in self.tie:
            if par not in RIGIDITY_KEYS or par == self.parameter or keys.count(par) > 1:
                raise ValueError(f"tie {par!r}: a rigidity key other than {self.parameter!r}, "
                                 "each at most once")
            if not float(factor) > 0:
                raise ValueError(f"tie {par!r}: factor {factor!r} must be > 0")

    def describe_tie(self) -> str:
        """``"kxx = 2.6 x kzz, kyy = ..."`` (empty without a tie)."""
        return ", ".join(f"{par} = {float(f):g} x {self.parameter}" for par, f in self.tie)

    @property
    def name(self) -> str:
        return f"{self.target}.{self.parameter}"

    def value(self, z):
        """Physical value of the scaled variable ``z`` (0 -> lower, 1 -> upper)."""
        return self.lower + np.asarray(z, dtype=float) * (self.upper - self.lower)

    def scaled(self, value):
        """Scaled variable of a physical value."""
        return (np.asarray(value, dtype=float) - self.lower) / (self.upper - self.lower)


@dataclass(frozen=True)
class Objective:
    """An energy-Function output at one speed or over a band.

    Attributes
    ----------
    quantity : one of :data:`casadi_model.energy.ENERGY_OUTPUTS`
    speeds : speeds (rad/s); empty means the pump's ``excitation.speed``
    measure : ``"mean"`` or ``"worst"`` over the speeds (ignored for one speed)

    Examples
    --------
    >>> Objective("transmitted_force_N", (300.0, 350.0), "worst").describe()
    'worst transmitted_force_N over 2 speeds 300-350 rad/s'
    """

    quantity: str
    speeds: tuple = ()
    measure: str = "mean"

    def __post_init__(self):
        if self.quantity not in ENERGY_OUTPUTS:
            raise ValueError(f"objective {self.quantity!r} is not one of {ENERGY_OUTPUTS}")
        if self.measure not in ("mean", "worst"):
            raise ValueError(f"measure {self.measure!r} is not mean or worst")

    @property
    def epigraph(self) -> bool:
        return len(self.speeds) > 1 and self.measure == "worst"

    def describe(self) -> str:
        if not self.speeds:
            return f"{self.quantity} at the pump's speed"
        if len(self.speeds) == 1:
            return f"{self.quantity} at {self.speeds[0]:g} rad/s"
        return (f"{self.measure} {self.quantity} over {len(self.speeds)} speeds "
                f"{min(self.speeds):g}-{max(self.speeds):g} rad/s")


@dataclass(frozen=True)
class ResonanceConstraint:
    """All natural frequencies below (``side="below"``) or above ``omega_rad_s``.

    ``eps`` is the required smallest eigenvalue of the dimensionless matrix
    ``W (c M - K) W`` (about ``1 - omega_j^2 / omega_c^2`` for a decoupled mode).
    """

    omega_rad_s: float
    side: str = "below"
    eps: float = 1e-4


@dataclass(frozen=True)
class SagConstraint:
    """Static z sag under gravity at most ``max_sag_m`` (m)."""

    max_sag_m: float


# ---------------------------------------------------------------------------- the NLP


def _selection(pump: Pump, variables) -> np.ndarray:
    """(n_p, n_var) matrix: column j holds 1 at the entries of ``p`` variable j sets and the
    tie factor at the entries it ties (``p_entry = factor x value``).

    Raises ValueError when two variables (or a variable and a tie) set the same entry.
    """
    layout = parameter_layout(pump)
    S = np.zeros((layout.size, len(variables)))
    for j, v in enumerate(variables):
        for i in pump.select(v.target):
            for par, factor in ((v.parameter, 1.0),) + tuple(v.tie):
                k = layout.spring_index(i, par)
                if np.any(S[k] != 0):
                    raise ValueError(f"two variables set {par} of spring {i + 1} "
                                     f"({v.name})")
                S[k, j] = float(factor)
    return S


def quantity_function(n_springs: int, harmonics: tuple, quantity: str) -> ca.Function:
    """``p -> quantity`` as a single-output SX Function cut from the energy Function.

    >>> f = quantity_function(5, (1,), "paper_total_J")
    >>> f.n_in(), f.n_out()
    (1, 1)
    """
    ef = energy_function(n_springs, tuple(harmonics))
    p = ca.SX.sym("p", ef.size1_in(0))
    out = ef(p)[ENERGY_OUTPUTS.index(quantity)]
    return ca.Function(quantity, [p], [out], ["p"], [quantity])


@dataclass
class Solution:
    """One IPOPT solve, in physical and scaled variables.

    Attributes
    ----------
    z : scaled design variables; values : physical values
    objective : the objective in its unit (J, N, N m; the worst or mean over a band)
    status, success, iterations, solve_time_s : IPOPT's return status and the wall time of the call
    w, lam_w, lam_g, lam_p : the full NLP vector and IPOPT's multipliers
    log : IPOPT's output of this solve
    """

    z: np.ndarray
    values: np.ndarray
    objective: float
    status: str
    success: bool
    iterations: int
    solve_time_s: float
    w: np.ndarray
    lam_w: np.ndarray
    lam_g: np.ndarray
    lam_p: np.ndarray
    log: str = ""


class Problem:
    """A built NLP over scaled design variables, reusable for any pump with the same springs.

    Use :func:`build_problem`. The NLP parameter is ``q = [p, f_scale]``: the full numeric
    parameter vector (its design entries are overwritten by the variables) and the objective
    scale.
    """

    def __init__(self, pump, variables, objective, resonance=None, sag=None, ipopt=None,
                 method="ipopt"):
        t0 = time.perf_counter()
        self.pump = pump
        self.variables = tuple(variables)
        self.objective = objective
        self.resonance = resonance
        self.sag = sag
        layout = parameter_layout(pump)
        self.layout = layout
        model = model_for(pump)
        self.n_springs = model.n_springs
        n, n_p = len(self.variables), layout.size
        self.n = n
        S = _selection(pump, self.variables)
        self.selection = S
        keep = 1.0 - np.any(S != 0, axis=1)
        lo = np.array([v.lower for v in self.variables])
        span = np.array([v.upper - v.lower for v in self.variables])
        speeds = tuple(float(s) for s in objective.speeds) or (pump.excitation.speed,)
        self.speeds = np.asarray(speeds)
        n_s = len(speeds)
        s_idx = layout.index("excitation.speed")
        self.speed_index = s_idx
        fq = quantity_function(model.n_springs, model.harmonics, objective.quantity)
        self.quantity_function = fq

        z = ca.MX.sym("z", n)
        q = ca.MX.sym("q", n_p + 1)
        P, f_scale = q[:n_p], q[n_p]
        p_full = keep * P + ca.mtimes(ca.DM(S), lo + z * span)
        if objective.speeds:
            e_s = ca.DM.zeros(n_p, 1)
            e_s[s_idx] = 1
            p_band = ca.repmat(p_full, 1, n_s) + ca.mtimes(
                e_s, ca.DM(self.speeds).T - p_full[s_idx])
        else:
            p_band = p_full
        vals = (fq.map(n_s)(p_band) if n_s > 1 else fq(p_band)) / f_scale  # 1 x n_s
        self.p_full_function = ca.Function("p_full", [z, q], [p_full])
        measure = ca.mmax(vals) if objective.epigraph else ca.sum2(vals) / n_s
        self.objective_function = ca.Function("objective", [z, q], [measure * f_scale])
        self.band_function = ca.Function("band", [z, q], [vals * f_scale])
        self.band_jac_function = ca.Function("band_jac", [z, q],
                                             [ca.jacobian(vals.T * f_scale, z)])

        w_parts, lbw, ubw, g_parts, lbg, ubg = [z], [0.0] * n, [1.0] * n, [], [], []
        self.g_kinds: list[str] = []
        if objective.epigraph:
            t = ca.MX.sym("t")
            w_parts.append(t)
            lbw.append(-np.inf)
            ubw.append(np.inf)
            f_obj = t
            g_parts.append((vals - t).T)
            lbg += [-np.inf] * n_s
            ubg += [0.0] * n_s
            self.g_kinds += [f"band[{k}]" for k in range(n_s)]
        else:
            f_obj = measure
        K = ca.MX(model.functions["stiffness_matrix"](p_full))
        M = ca.MX(model.functions["mass_matrix"](p_full))
        self.km_function = ca.Function("KM", [z, q], [K, M])
        if resonance is not None:
            c = float(resonance.omega_rad_s) ** 2
            Wd = 1.0 / ca.sqrt(c * ca.diag(M))
            A = c * M - K if resonance.side == "below" else K - c * M
            A = (Wd @ Wd.T) * A
            self.resonance_matrix = ca.Function("A_res", [z, q], [A])
            Lv = ca.MX.sym("L", 15)  # strictly lower part of a unit lower-triangular L
            Dv = ca.MX.sym("D", 6)  # pivots, bounded below by eps: A = L diag(D) L^T
            Lm = ca.MX.eye(6) + ca.MX(_strict_lower(6), Lv)
            R = A - resonance.eps * ca.MX.eye(6) - ca.mtimes([Lm, ca.diag(Dv), Lm.T])
            w_parts += [Lv, Dv]
            lbw += [-np.inf] * 15 + [0.0] * 6
            ubw += [np.inf] * 21
            g_parts.append(ca.vertcat(*[R[i, j] for j in range(6) for i in range(j, 6)]))
            lbg += [0.0] * 21
            ubg += [0.0] * 21
            self.g_kinds += [f"ldl[{k}]" for k in range(21)]
        if sag is not None:
            x_s = model.functions["static_displacement"](p_full)
            sag_m = -x_s[2]
            self.sag_function = ca.Function("sag", [z, q], [sag_m])
            self.sag_jac_function = ca.Function("sag_jac", [z, q], [ca.jacobian(sag_m, z)])
            g_parts.append(sag_m / sag.max_sag_m)
            lbg.append(-np.inf)
            ubg.append(1.0)
            self.g_kinds.append("sag")
        self.n_w = sum(x.numel() for x in w_parts)
        w = ca.vertcat(*w_parts)
        g = ca.vertcat(*g_parts) if g_parts else ca.MX(0, 1)
        self.lbw, self.ubw = np.array(lbw), np.array(ubw)
        self.lbg, self.ubg = np.array(lbg), np.array(ubg)
        self.nlp_functions = {
            "f": ca.Function("f", [w, q], [f_obj]),
            "g": ca.Function("g", [w, q], [g]),
            "grad_f": ca.Function("grad_f", [w, q], [ca.gradient(f_obj, w)]),
            "jac_g": ca.Function("jac_g", [w, q], [ca.jacobian(g, w)]),
        }
        lam_g = ca.MX.sym("lam_g", g.numel())
        lag = f_obj + (ca.dot(lam_g, g) if g.numel() else 0)
        self.sensitivity_function = ca.Function("dL_dq", [w, q, lam_g], [ca.gradient(lag, q)])
        self.grad_z_function = ca.Function("grad_z", [z, q],
                                           [ca.gradient(measure * f_scale, z)])
        if method not in ("ipopt", "sqpmethod"):
            raise ValueError(f"method {method!r} is not ipopt or sqpmethod")
        self.method = method
        self.log_path = tempfile.NamedTemporaryFile(prefix="ipopt-", suffix=".log",
                                                    delete=False).name
        if method == "ipopt":
            opts = dict(IPOPT_OPTIONS)
            opts.update({f"ipopt.{k}": v for k, v in (ipopt or {}).items()})
            opts["ipopt.output_file"] = self.log_path
            if n_s > EXPAND_MAX_SPEEDS and "hessian_approximation" not in (ipopt or {}):
                # many speeds: the exact Hessian of the mapped band costs more than it saves
                # (benchmarks/bench_optimise.py: 300 speeds 0.23 s exact vs 0.05 s L-BFGS)
                opts["ipopt.hessian_approximation"] = "limited-memory"
        else:
            opts = dict(SQP_OPTIONS)
            extra = dict(ipopt or {})
            if "tol" in extra:
                tol = extra.pop("tol")
                opts.update({"tol_pr": tol, "tol_du": tol})
            opts.update(extra)
        opts["expand"] = n_s <= EXPAND_MAX_SPEEDS
        self.solver = ca.nlpsol("solver", method, {"x": w, "p": q, "f": f_obj, "g": g}, opts)
        self.p0 = parameter_vector(pump)
        self.z0 = np.clip([v.scaled(x) for v, x in zip(self.variables, self.pump_values())],
                          0.0, 1.0)
        self.f_scale = abs(float(self.objective_function(self.z0, self._q(1.0)))) or 1.0
        self.build_time_s = time.perf_counter() - t0

    # -- helpers -----------------------------------------------------------------------------
    def _q(self, f_scale=None, p=None):
        p = self.p0 if p is None else np.asarray(p, dtype=float)
        return np.append(p, self.f_scale if f_scale is None else f_scale)

    def pump_values(self) -> np.ndarray:
        """The pump's own value of each variable (first spring of its target)."""
        out = []
        for v in self.variables:
            i = self.pump.select(v.target)[0]
            out.append(self.p0[self.layout.spring_index(i, v.parameter)])
        return np.array(out)

    def values(self, z) -> np.ndarray:
        """Physical values of scaled variables."""
        return np.array([v.value(x) for v, x in zip(self.variables, np.asarray(z).ravel())])

    def evaluate(self, Z, p=None) -> np.ndarray:
        """Objective (in its unit) at the columns of ``Z`` (n x N scaled points).

        >>> import numpy as np
        >>> from pathlib import Path
        >>> from casadi_model.loader import load_pump
        >>> pump = load_pump(Path(__file__).parents[1] / "studies" / "pumps" / "baseline.yaml")
        >>> prob = build_problem(pump, [Variable("suspension", "kzz", 3700, 18700)],
        ...                      Objective("paper_total_J"))
        >>> prob.evaluate(prob.z0[:, None]).round(4).tolist()  # the baseline
        [1.1011]
        """
        Z = np.atleast_2d(np.asarray(Z, dtype=float))
        f = self.objective_function.map(Z.shape[1])
        return np.asarray(f(Z, self._q(p=p))).ravel()

    def full_parameters(self, z, p=None) -> np.ndarray:
        """The parameter vector ``p`` with the design entries set from ``z``."""
        return np.asarray(self.p_full_function(np.asarray(z, float), self._q(p=p))).ravel()

    def initial_w(self, z0, p=None) -> np.ndarray:
        """A starting NLP vector: ``z0``, a feasible epigraph value and Cholesky factor."""
        q = self._q(p=p)
        parts = [np.asarray(z0, dtype=float).ravel()]
        if self.objective.epigraph:
            parts.append([float(np.max(np.asarray(self.band_function(z0, q)))) / self.f_scale])
        if self.resonance is not None:
            A = np.asarray(self.resonance_matrix(z0, q)) - self.resonance.eps * np.eye(6)
            lam, vec = np.linalg.eigh(0.5 * (A + A.T))
            A_pd = (vec * np.maximum(lam, 1e-3)) @ vec.T
            C = np.linalg.cholesky(A_pd)
            d = np.diag(C)
            parts += [_strict_lower_entries(C / d), d**2]
        return np.concatenate([np.ravel(x) for x in parts])

    def solve(self, z0=None, p=None, fixed=None) -> Solution:
        """Solve from ``z0`` (default: the pump's values) with IPOPT.

        ``fixed`` maps variable index -> scaled value held fixed (used for ``no_effect``).
        """
        z0 = self.z0 if z0 is None else np.asarray(z0, dtype=float)
        lbw, ubw = self.lbw.copy(), self.ubw.copy()
        for j, zj in (fixed or {}).items():
            lbw[j] = ubw[j] = zj
            z0 = z0.copy()
            z0[j] = zj
        w0 = self.initial_w(z0, p)
        before = os.path.getsize(self.log_path) if os.path.exists(self.log_path) else 0
        t0 = time.perf_counter()
        res = self.solver(x0=w0, p=self._q(p=p), lbx=lbw, ubx=ubw, lbg=self.lbg, ubg=self.ubg)
        elapsed = time.perf_counter() - t0
        stats = self.solver.stats()
        with open(self.log_path, encoding="utf-8", errors="replace") as fh:
            fh.seek(before)
            log = fh.read()
        if self.method == "sqpmethod":
            log = (f"CasADi sqpmethod (qpsol qrqp, exact Hessian, eigen-clip convexification)\n"
                   f"return status: {stats['return_status']}\niterations: "
                   f"{stats['iter_count']}\nwall time of the call: {elapsed:.6f} s\n")
        w = np.asarray(res["x"]).ravel()
        z = np.clip(w[: self.n], 0.0, 1.0)
        return Solution(
            z=z, values=self.values(z), objective=float(self.evaluate(z[:, None], p)[0]),
            status=stats["return_status"], success=bool(stats["success"]),
            iterations=int(stats["iter_count"]), solve_time_s=elapsed, w=w,
            lam_w=np.asarray(res["lam_x"]).ravel(), lam_g=np.asarray(res["lam_g"]).ravel(),
            lam_p=np.asarray(res["lam_p"]).ravel(), log=log)

    def close(self):
        """Remove the temporary IPOPT log file."""
        if not hasattr(self, "log_path"):
            return
        try:
            os.unlink(self.log_path)
        except OSError:
            pass

    def __del__(self):  # pragma: no cover - best effort cleanup
        self.close()


def _strict_lower(n: int) -> ca.Sparsity:
    """Sparsity of the strictly lower triangle of an n x n matrix."""
    rows = [i for j in range(n) for i in range(j + 1, n)]
    cols = [j for j in range(n) for i in range(j + 1, n)]
    return ca.Sparsity.triplet(n, n, rows, cols)


def _strict_lower_entries(L: np.ndarray) -> np.ndarray:
    """Strictly-lower entries in CasADi's column-major nonzero order (as :func:`_strict_lower`).

    >>> _strict_lower_entries(np.arange(9.0).reshape(3, 3)).tolist()
    [3.0, 6.0, 7.0]
    """
    return np.concatenate([L[j + 1:, j] for j in range(L.shape[0])])


def build_problem(pump, variables, objective, resonance=None, sag=None, ipopt=None,
                  method="ipopt") -> Problem:
    """Build the NLP (see module docstring) for a pump.

    Parameters
    ----------
    pump : Pump
    variables : sequence of Variable
    objective : Objective
    resonance : ResonanceConstraint, optional
    sag : SagConstraint, optional
    ipopt : dict, optional
        Extra solver options (for IPOPT without the ``ipopt.`` prefix), e.g.
        ``{"max_iter": 1}``.
    method : {"ipopt", "sqpmethod"}
        IPOPT (default: robust, logged) or CasADi's ``sqpmethod`` with the ``qrqp`` active-set
        QP solver (:data:`SQP_OPTIONS`), the lighter solver for tiny problems.

    Returns
    -------
    Problem
    """
    return Problem(pump, variables, objective, resonance, sag, ipopt, method)


# ---------------------------------------------------------------------------- analyses


def kkt_residual(prob: Problem, w, p=None, fixed=(), tol=ACTIVE_TOL) -> dict:
    """KKT check without IPOPT's multipliers.

    Active set: bounds within ``tol`` (scaled), inequality constraints within ``tol`` of a bound,
    all equalities. Multipliers come from a bounded least-squares fit of
    ``grad f + A mu = 0`` (``mu >= 0`` for inequalities); the residual is the infinity norm of
    what is left, in scaled variables and the scaled objective. With bounds only, this is the
    infinity norm of the projected gradient.

    Returns
    -------
    dict with ``stationarity`` (the residual), ``primal_infeasibility`` and ``active``.
    """
    q = prob._q(p=p)
    w = np.asarray(w, dtype=float)
    gf = np.asarray(prob.nlp_functions["grad_f"](w, q)).ravel()
    g = np.asarray(prob.nlp_functions["g"](w, q)).ravel()
    J = np.asarray(prob.nlp_functions["jac_g"](w, q)) if g.size else np.zeros((0, w.size))
    cols, lb, ub, active = [], [], [], []
    lbw, ubw = prob.lbw.copy(), prob.ubw.copy()
    for j in fixed:
        lbw[j] = ubw[j] = w[j]
    for i in range(w.size):
        e = np.zeros(w.size)
        e[i] = 1.0
        if lbw[i] == ubw[i]:
            cols.append(e); lb.append(-np.inf); ub.append(np.inf)
            continue
        if w[i] - lbw[i] <= tol:
            cols.append(-e); lb.append(0.0); ub.append(np.inf); active.append(("lower", i))
        elif ubw[i] - w[i] <= tol:
            cols.append(e); lb.append(0.0); ub.append(np.inf); active.append(("upper", i))
    viol = 0.0
    for k in range(g.size):
        lo, hi = prob.lbg[k], prob.ubg[k]
        viol = max(viol, lo - g[k], g[k] - hi, 0.0)
        if lo == hi:
            cols.append(J[k]); lb.append(-np.inf); ub.append(np.inf)
        elif np.isfinite(hi) and hi - g[k] <= tol * max(1.0, abs(hi)):
            cols.append(J[k]); lb.append(0.0); ub.append(np.inf); active.append(("g_upper", k))
        elif np.isfinite(lo) and g[k] - lo <= tol * max(1.0, abs(lo)):  # -inf: never active
            cols.append(-J[k]); lb.append(0.0); ub.append(np.inf); active.append(("g_lower", k))
    if cols:
        A = np.array(cols).T
        fit = scipy.optimize.lsq_linear(A, -gf, bounds=(lb, ub), method="bvls", tol=1e-14)
        r = gf + A @ fit.x
    else:
        r = gf
    return {"stationarity": float(np.max(np.abs(r))) if r.size else 0.0,
            "primal_infeasibility": float(viol), "active": active}


def sobol_points(dim: int, count: int, seed: int) -> np.ndarray:
    """``count`` scrambled Sobol points in [0, 1]^dim (deterministic for a seed).

    >>> sobol_points(2, 3, seed=0).shape
    (3, 2)
    """
    m = max(0, math.ceil(math.log2(max(count, 1))))
    return qmc.Sobol(dim, scramble=True, seed=seed).random_base2(m)[:count]


def no_effect_variables(prob: Problem, samples: int = 33, rtol: float = 1e-12) -> list[int]:
    """Indices of variables whose gradient vanishes at every sample point of the box.

    Samples: the box centre, the pump's point and a scrambled Sobol set (seed 0). A gradient
    counts as zero below ``rtol`` times the objective scale.

    >>> from pathlib import Path
    >>> from casadi_model.loader import load_pump
    >>> pump = load_pump(Path(__file__).parents[1] / "studies" / "pumps" / "baseline.yaml")
    >>> vs = [Variable("suspension", k, 0.5, 5.0) for k in ("ktx", "kty")]
    >>> no_effect_variables(build_problem(pump, vs, Objective("paper_total_J")))
    [0]
    """
    pts = sobol_points(prob.n, samples, seed=0)
    Z = np.vstack([np.full(prob.n, 0.5), prob.z0, pts]).T
    G = np.asarray(prob.grad_z_function.map(Z.shape[1])(Z, prob._q()))
    return [j for j in range(prob.n) if np.max(np.abs(G[j])) <= rtol * prob.f_scale]


@dataclass
class GridCheck:
    """Best point of a dense grid over the box (feasible points only)."""

    points: int
    per_axis: int
    best_objective: float
    best_values: np.ndarray
    feasible: int

    def gap(self, objective: float) -> float:
        """IPOPT's objective minus the grid best (<= 0: IPOPT at least as good)."""
        return objective - self.best_objective


def feasible_mask(prob: Problem, Z) -> np.ndarray:
    """Which columns of ``Z`` satisfy the constraints, checked physically (eigenvalues, sag)."""
    Z = np.atleast_2d(Z)
    ok = np.ones(Z.shape[1], dtype=bool)
    q = prob._q()
    if prob.resonance is not None:
        A = np.asarray(prob.resonance_matrix.map(Z.shape[1])(Z, q)).reshape(6, Z.shape[1], 6)
        A = np.transpose(A, (1, 0, 2))
        ok &= np.linalg.eigvalsh(0.5 * (A + np.transpose(A, (0, 2, 1))))[:, 0] \
            >= prob.resonance.eps * (1 - 1e-6)
    if prob.sag is not None:
        s = np.asarray(prob.sag_function.map(Z.shape[1])(Z, q)).ravel()
        ok &= s <= prob.sag.max_sag_m * (1 + 1e-9)
    return ok


def grid_check(prob: Problem, active: list[int], base_z, per_axis: int) -> GridCheck:
    """Dense grid over the variables ``active`` (others held at ``base_z``)."""
    axes = [np.linspace(0.0, 1.0, per_axis)] * len(active)
    mesh = np.meshgrid(*axes, indexing="ij")
    Z = np.repeat(np.asarray(base_z, float)[:, None], mesh[0].size, axis=1)
    for k, j in enumerate(active):
        Z[j] = mesh[k].ravel()
    f = prob.evaluate(Z)
    ok = feasible_mask(prob, Z)
    f = np.where(ok, f, np.inf)
    b = int(np.argmin(f))
    return GridCheck(points=Z.shape[1], per_axis=per_axis, best_objective=float(f[b]),
                     best_values=prob.values(Z[:, b]), feasible=int(ok.sum()))


def multistart(prob: Problem, starts: int, fixed: dict) -> list[Solution]:
    """Solves from ``starts`` scrambled Sobol points (seed 1) of the box.

    With constraints, only feasible points (:func:`feasible_mask`) are used as starts, drawn
    from up to 16 times as many Sobol points.
    """
    pts = sobol_points(prob.n, starts, seed=1)
    if prob.resonance is not None or prob.sag is not None:
        cand = sobol_points(prob.n, 16 * starts, seed=1)
        for j, zj in fixed.items():
            cand[:, j] = zj
        pts = cand[feasible_mask(prob, cand.T)][:starts]
    return [prob.solve(z0=z, fixed=fixed) for z in pts]


@dataclass
class ScipyCheck:
    """An SLSQP solve of the same objective (CasADi Function values and exact gradients)."""

    values: np.ndarray
    objective: float
    success: bool
    message: str
    iterations: int
    time_s: float


def scipy_check(prob: Problem, fixed: dict, z0=None) -> ScipyCheck:
    """SLSQP in the scaled box; epigraph for ``worst``; resonance via eigenvalues (numpy)."""
    q = prob._q()
    free = [j for j in range(prob.n) if j not in fixed]
    base = prob.z0.copy() if z0 is None else np.asarray(z0, float).copy()
    for j, v in fixed.items():
        base[j] = v

    def full(x):
        z = base.copy()
        z[free] = x[: len(free)]
        return z

    nf = len(free)
    band = prob.band_function
    cons = []
    if prob.objective.epigraph:
        def fun(x):
            return x[-1]

        def jac(x):
            out = np.zeros_like(x)
            out[-1] = 1.0
            return out

        def c_band(x):
            return x[-1] - np.asarray(band(full(x), q)).ravel() / prob.f_scale

        def cj_band(x):
            z = full(x)
            Jz = np.asarray(prob.band_jac_function(z, q))[:, free] / prob.f_scale
            return np.hstack([-Jz, np.ones((Jz.shape[0], 1))])

        cons.append({"type": "ineq", "fun": c_band, "jac": cj_band})
        x0 = np.append(base[free], float(np.max(np.asarray(band(base, q)))) / prob.f_scale)
        bounds = [(0.0, 1.0)] * nf + [(None, None)]
    else:
        def fun(x):
            return float(prob.objective_function(full(x), q)) / prob.f_scale

        def jac(x):
            return np.asarray(prob.grad_z_function(full(x), q)).ravel()[free] / prob.f_scale

        x0 = base[free]
        bounds = [(0.0, 1.0)] * nf
    if prob.sag is not None:
        cons.append({
            "type": "ineq",
            "fun": lambda x: np.array([1.0 - float(prob.sag_function(full(x), q))
                                       / prob.sag.max_sag_m]),
            "jac": lambda x: np.pad(-np.asarray(prob.sag_jac_function(full(x), q))[:, free]
                                    / prob.sag.max_sag_m, ((0, 0), (0, len(x) - nf)))})
    if prob.resonance is not None:
        def c_res(x):
            A = np.asarray(prob.resonance_matrix(full(x), q))
            return np.array([np.linalg.eigvalsh(0.5 * (A + A.T))[0] - prob.resonance.eps])

        cons.append({"type": "ineq", "fun": c_res})
    t0 = time.perf_counter()
    res = scipy.optimize.minimize(fun, x0, jac=jac, bounds=bounds, constraints=cons,
                                  method="SLSQP", options={"ftol": 1e-14, "maxiter": 500})
    dt = time.perf_counter() - t0
    z = full(np.clip(res.x, 0, 1) if not prob.objective.epigraph
             else np.append(np.clip(res.x[:nf], 0, 1), res.x[-1]))
    return ScipyCheck(values=prob.values(z), objective=float(prob.evaluate(z[:, None])[0]),
                      success=bool(res.success), message=str(res.message),
                      iterations=int(res.nit), time_s=dt)


def resonance_check(prob: Problem, z) -> dict:
    """Full eigen-analysis at ``z``: the natural frequencies against the constraint."""
    from .modal import modal_analysis

    K, M = (np.asarray(x) for x in prob.km_function(np.asarray(z, float), prob._q()))
    modal = modal_analysis(K, M)
    omega = modal.omega_rad_s
    out = {"natural_frequencies_rad_s": omega.tolist(), "dominant_dof": modal.dominant_dof}
    if prob.resonance is not None:
        wc = prob.resonance.omega_rad_s
        ok = bool(np.all(omega < wc)) if prob.resonance.side == "below" else bool(
            np.all(omega > wc))
        out.update({"limit_rad_s": wc, "side": prob.resonance.side, "satisfied": ok,
                    "closest_rad_s": float(omega.max() if prob.resonance.side == "below"
                                           else omega.min())})
    return out


SENSITIVITY_PARAMETERS = tuple(p for p in HEAD_PARAMETERS)


@dataclass
class Sensitivity:
    """Derivatives of the optimal objective with respect to pump data (envelope theorem).

    ``dJ*/dtheta = d/dtheta [f + lam_g^T g]`` at the optimum (bounds on the scaled variables
    do not depend on the data). Checked against IPOPT's ``lam_p`` (which is ``-dL/dp``).
    """

    frame: pd.DataFrame
    lam_p_agreement: float

    def to_frame(self) -> pd.DataFrame:
        return self.frame


def sensitivity(prob: Problem, sol: Solution, unit: str) -> Sensitivity:
    """Table of ``dE*/dtheta`` and the elasticity ``(theta/E*) dE*/dtheta`` per data entry.

    Rows: the head entries of ``p`` (mass, inertia, gravity, excitation); ``excitation.speed``
    is left out when the objective sets its own speed or band.
    """
    q = prob._q()
    d = np.asarray(prob.sensitivity_function(sol.w, q, sol.lam_g)).ravel()
    agree = float(np.max(np.abs(d[:-1] + sol.lam_p[:-1]))) / max(1e-300, np.max(np.abs(d)))
    d_phys = d[: len(q) - 1] * prob.f_scale
    p_opt = prob.full_parameters(sol.z)
    rows = []
    for i, name in enumerate(SENSITIVITY_PARAMETERS):
        if name == "excitation.speed" and prob.objective.speeds:
            continue  # the study's own speed(s) replace the pump's: not a datum here
        theta = p_opt[i]
        rows.append({"parameter": name, "value": theta, f"dE_dtheta_{unit}_per_unit": d_phys[i],
                     "elasticity": theta * d_phys[i] / sol.objective if sol.objective else 0.0,
                     f"change_for_plus_1pct_{unit}": 0.01 * theta * d_phys[i]})
    frame = pd.DataFrame(rows)
    return Sensitivity(frame=frame, lam_p_agreement=agree)


def objective_at(pump: Pump, objective: Objective, changes=()) -> float:
    """The objective (its unit; worst or mean over its band) of ``pump`` with ``changes``.

    ``changes``: ``[(target, parameter, value)]`` set on every spring of ``target`` in the
    parameter vector, nothing else moved (one-at-a-time "levers"). Evaluated with the same
    :func:`quantity_function` the NLP is built from.

    >>> from pathlib import Path
    >>> from casadi_model.loader import load_pump
    >>> pump = load_pump(Path(__file__).parents[1] / "studies" / "pumps" / "baseline.yaml")
    >>> round(objective_at(pump, Objective("paper_total_J"), [("suspension", "kzz", 18700)]), 5)
    0.24536
    """
    model = model_for(pump)
    layout = parameter_layout(pump)
    p = parameter_vector(pump).copy()
    for target, parameter, value in changes:
        for i in pump.select(target):
            p[layout.spring_index(i, parameter)] = float(value)
    s_idx = layout.index("excitation.speed")
    speeds = tuple(float(x) for x in objective.speeds) or (float(p[s_idx]),)
    P = np.repeat(p[:, None], len(speeds), axis=1)
    P[s_idx] = speeds
    fq = quantity_function(model.n_springs, model.harmonics, objective.quantity)
    vals = np.asarray(fq.map(len(speeds))(P)).ravel()
    return float(vals.max() if objective.epigraph else vals.mean())


def curve(prob: Problem, z_opt, j: int, points: int) -> pd.DataFrame:
    """Objective against variable ``j`` over its box, the others at ``z_opt``."""
    Z = np.repeat(np.asarray(z_opt, float)[:, None], points, axis=1)
    Z[j] = np.linspace(0.0, 1.0, points)
    v = prob.variables[j]
    frame = pd.DataFrame({v.name: v.value(Z[j]), "objective": prob.evaluate(Z)})
    frame["feasible"] = feasible_mask(prob, Z).astype(int)
    return frame


# ---------------------------------------------------------------------------- a full run


@dataclass
class OptimisationResult:
    """An optimum with its proof (grid, multistart, KKT, scipy), or a failed solve."""

    problem: Problem
    solution: Solution
    fixed: dict
    no_effect: list
    kkt: dict | None = None
    grid: GridCheck | None = None
    starts: list = field(default_factory=list)
    scipy: ScipyCheck | None = None

    @property
    def success(self) -> bool:
        return self.solution.success

    def active_bounds(self) -> list[dict]:
        """``{variable, bound, multiplier}`` for design variables within 1e-6 of a bound.

        ``multiplier``: IPOPT's bound multiplier converted to objective units per variable
        unit; CasADi's sign convention (negative at a lower bound, positive at an upper one),
        its magnitude is how much the optimum would fall per unit the bound is relaxed.
        """
        out = []
        prob, sol = self.problem, self.solution
        for j, v in enumerate(prob.variables):
            if j in self.fixed:
                continue
            for bound, dist in (("lower", sol.z[j]), ("upper", 1.0 - sol.z[j])):
                if dist <= ACTIVE_TOL:
                    out.append({"variable": v.name, "bound": bound,
                                "multiplier": float(sol.lam_w[j]) * prob.f_scale
                                / (v.upper - v.lower)})
        return out

    def optimum(self, build_time_s: float) -> dict:
        """The ``optimum`` block of ``summary.json`` (no values when the solve failed)."""
        sol = self.solution
        base = {"status": sol.status, "success": sol.success, "iterations": sol.iterations,
                "solve_time_s": sol.solve_time_s, "build_time_s": build_time_s}
        if not sol.success:
            return base
        return {
            "variables": {v.name: float(x) for v, x in zip(self.problem.variables, sol.values)},
            "objective": sol.objective, **base, "active_bounds": self.active_bounds(),
            "no_effect": [self.problem.variables[j].name for j in self.no_effect],
            "kkt_residual": self.kkt["stationarity"],
        }

    def verification(self) -> dict:
        """The ``verification`` block of ``summary.json``."""
        sol = self.solution
        out = {}
        if self.kkt is not None:
            out["kkt"] = {"stationarity_inf": self.kkt["stationarity"],
                          "primal_infeasibility": self.kkt["primal_infeasibility"],
                          "active_set": [f"{k}:{i}" for k, i in self.kkt["active"]]}
        if self.grid is not None:
            out["grid"] = {"points": self.grid.points, "per_axis": self.grid.per_axis,
                           "feasible": self.grid.feasible,
                           "best_objective": self.grid.best_objective,
                           "best_variables": {v.name: float(x) for v, x in
                                              zip(self.problem.variables, self.grid.best_values)},
                           "ipopt_minus_grid": self.grid.gap(sol.objective),
                           "ipopt_not_worse": bool(self.grid.gap(sol.objective)
                                                   <= 1e-9 * abs(sol.objective))}
        if self.starts:
            objs = np.array([s.objective for s in self.starts if s.success])
            out["multistart"] = {
                "starts": len(self.starts), "converged": int(len(objs)),
                "feasible_starts_only": self.problem.resonance is not None
                or self.problem.sag is not None,
                "best_objective": float(objs.min()) if objs.size else None,
                "worst_objective": float(objs.max()) if objs.size else None,
                "ipopt_minus_best": float(sol.objective - objs.min()) if objs.size else None,
                "max_variable_spread_scaled": float(np.max(np.ptp(
                    np.array([s.z for s in self.starts if s.success]), axis=0)))
                if objs.size else None,
                "mean_iterations": float(np.mean([s.iterations for s in self.starts])),
            }
        if self.scipy is not None:
            sc = self.scipy
            rel = abs(sc.objective - sol.objective) / max(abs(sol.objective), 1e-300)
            out["scipy"] = {
                "method": "SLSQP (CasADi objective and exact gradient; resonance by eigvalsh)",
                "success": sc.success, "message": sc.message, "iterations": sc.iterations,
                "solve_time_s": sc.time_s, "objective": sc.objective,
                "variables": {v.name: float(x) for v, x in
                              zip(self.problem.variables, sc.values)},
                "objective_rel_diff": rel,
                "max_variable_diff_scaled": float(np.max(np.abs(
                    [v.scaled(a) - v.scaled(b) for v, a, b in
                     zip(self.problem.variables, sc.values, sol.values)]))),
                "agree": bool(rel <= 1e-6),
            }
        return out


def optimise(prob: Problem, grid_per_axis: int = 0, starts: int = 0,
             with_scipy: bool = True) -> OptimisationResult:
    """Find ``no_effect`` variables (fixed at the pump's value), solve, and verify.

    Parameters
    ----------
    prob : Problem
    grid_per_axis : int
        Points per axis of the verification grid over the variables with an effect (0: none).
    starts : int
        Multistart solves (0: none).
    with_scipy : bool
        Run the SLSQP cross-check.
    """
    none = no_effect_variables(prob)
    fixed = {j: float(np.clip(prob.z0[j], 0.0, 1.0)) for j in none}
    sol = prob.solve(fixed=fixed)
    out = OptimisationResult(problem=prob, solution=sol, fixed=fixed, no_effect=none)
    if not sol.success:
        return out
    out.kkt = kkt_residual(prob, sol.w, fixed=list(fixed))
    active = [j for j in range(prob.n) if j not in fixed]
    if grid_per_axis and active:
        out.grid = grid_check(prob, active, sol.z, grid_per_axis)
    if starts:
        out.starts = multistart(prob, starts, fixed)
    if with_scipy:
        out.scipy = scipy_check(prob, fixed)
    return out


__all__ = [
    "IPOPT_OPTIONS", "SQP_OPTIONS", "GridCheck", "Objective", "OptimisationResult", "Problem",
    "ResonanceConstraint", "SagConstraint", "ScipyCheck", "Sensitivity", "Solution", "Variable",
    "build_problem", "curve", "feasible_mask", "grid_check", "kkt_residual", "multistart",
    "no_effect_variables", "objective_at", "optimise", "quantity_function", "resonance_check", "scipy_check",
    "sensitivity",
]

"""The inverse problems: the undisclosed spring layout and Ixx, and the crank radius.

Layout and Ixx (FINDINGS.md sections 2-4)
    Springs 1-4 sit at ``(c +- p, +- q, a)`` (any corner assignment gives the same K), the
    shockloop at ``(c, 0, h)``; metres from the CoM, z up. The six unknowns
    ``(a, h, c, p, q, Ixx)`` are fitted by IPOPT to the layout-dependent entries of the printed K
    and to the 18 frequencies of Table 2 (conditions change springs 1-4 only), each residual
    divided by half a unit of its last printed digit. The frequencies enter in closed form: with
    the pump's y-symmetric layout, K and M split into the blocks (x, z, theta_y) and
    (y, theta_x, theta_z); each block's eigenvalues are those of the symmetric 3x3 matrix
    ``L^-1 K_b L^-T`` (``M_b = L L^T``), computed by the trigonometric formula, so the whole
    least-squares problem is a smooth CasADi SX expression with exact derivatives. Within a
    block, sorted model frequencies are compared with the sorted printed ones: no mode labels
    are needed for the fit.

    Starting points: the printed K alone fixes ``c`` (from K[z,thy]), the three second moments
    (from K[thx,thx], K[thy,thy], K[thz,thz]) and ``4a + h`` (from K[x,thy]); ``a`` and ``h`` then
    solve a quadratic, whose two roots are both tried.

Crank radius (FINDINGS.md section 5)
    With the layout fixed, each published energy of the ``paper`` convention is a quadratic in
    ``R`` (through ``F1 = m_r R Omega^2``), whose coefficients come exactly from the CasADi
    energy Function and its derivatives. Each printed value gives an interval of ``R`` under the
    "rounded" reading (value +- half a unit) and under the "truncated" reading (value to value +
    one unit); the intervals of all six numbers are intersected.

Examples
--------
>>> roots = algebraic_roots_from_printed_k(19538.0, 7490.0, 1.1551)
>>> [round(r["h"], 4) for r in roots]
[0.0423, -0.1093]
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .assembly import N_HEAD, mass_matrix_expr, model_for, parameter_vector
from .energy import paper_energy_expr
from .errors import SolverError
from .lazy import lazy_module
from .paper import CONDITION_RIGIDITY, CONDITIONS, DOF_LABELS, PUBLISHED, TABLE2
from .pump import Pump

pd = lazy_module("pandas")

LAYOUT_NAMES = ("a_m", "h_m", "c_m", "p_m", "q_m", "Ixx")
LAYOUT_SCALE = np.array([1e-2, 1e-2, 1e-3, 1e-2, 1e-2, 1e-2])  # variables are O(1) in the NLP
BLOCKS = {"xz_thy": (0, 2, 4), "y_thx_thz": (1, 3, 5)}
FITTED_K_ENTRIES = ((0, 4), (1, 3), (1, 5), (2, 4), (3, 3), (3, 5), (4, 4), (5, 5))
IPOPT_OPTIONS = {
    "ipopt.print_level": 0,
    "print_time": False,
    "ipopt.sb": "yes",
    "ipopt.tol": 1e-10,
    "ipopt.acceptable_tol": 1e-8,
    "ipopt.max_iter": 500,
    "ipopt.hessian_approximation": "exact",
}


# ---------------------------------------------------------------------------- layout


def corner_positions(a, h, c, p, q):
    """Positions of springs 1-4 and the shockloop for a layout (SX or numbers).

    >>> corner_positions(-0.05, 0.04, -0.002, 0.03, 0.03)[4]
    (-0.002, 0.0, 0.04)

    Parameters
    ----------
    a, h : float or casadi.SX
        z of springs 1-4 and z of the shockloop (m from the CoM).
    c : float or casadi.SX
        x of the shockloop, the centre of springs 1-4 in x (m).
    p, q : float or casadi.SX
        Half the spacings of springs 1-4 in x and y: they sit at ``(c +- p, +- q, a)`` (m).

    Returns
    -------
    list of 5 tuples
        The positions of springs 1-4 and the shockloop ``(c, 0, h)`` (m).
    """
    corners = [(c + p, q, a), (c - p, q, a), (c - p, -q, a), (c + p, -q, a)]
    return corners + [(c, 0.0, h)]


def algebraic_roots_from_printed_k(kxy: float, kz: float, ktheta: float) -> list[dict]:
    """The two layouts that reproduce the printed K exactly in its layout moments.

    Assumes all five springs have shear rigidity ``kxy``, axial ``kz`` and flexural ``ktheta``
    (the baseline). Uses K[x,thy], K[z,thy], K[thx,thx], K[thy,thy], K[thz,thz].

    Parameters
    ----------
    kxy, kz : float
        Shear and axial rigidity of every spring (N/m).
    ktheta : float
        Flexural rigidity (N m/rad).

    Returns
    -------
    list of dict
        Each with keys ``a, h, c, p, q`` (m), shockloop-above root first.
    """
    pk = {
        f"{i}{j}": PUBLISHED[f"K[{DOF_LABELS[i]},{DOF_LABELS[j]}]"].value
        for i, j in FITTED_K_ENTRIES
    }
    s1 = pk["04"] / kxy  # sum rz = 4a + h
    c = -pk["24"] / kz / 5.0  # sum rx = 5c
    A = np.array([[kz, 0.0, kxy], [0.0, kz, kxy], [kxy, kxy, 0.0]])
    b = np.array([pk["33"] - 5 * ktheta, pk["44"] - 5 * ktheta, pk["55"]])
    sy2, sx2, sz2 = np.linalg.solve(A, b)  # sums of ry^2, rx^2, rz^2
    p = math.sqrt(max(sx2 - 5 * c**2, 0.0) / 4.0)
    q = math.sqrt(max(sy2, 0.0) / 4.0)
    roots = np.roots([20.0, -8.0 * s1, s1**2 - sz2]).real
    out = [{"a": float(a), "h": float(s1 - 4 * a), "c": c, "p": p, "q": q} for a in roots]
    return sorted(out, key=lambda r: -r["h"])


def _chol3(m):
    """Cholesky factor of a symmetric positive definite 3x3 SX matrix."""
    L = ca.SX.zeros(3, 3)
    for j in range(3):
        s = m[j, j] - sum(L[j, k] ** 2 for k in range(j))
        L[j, j] = ca.sqrt(s)
        for i in range(j + 1, 3):
            L[i, j] = (m[i, j] - sum(L[i, k] * L[j, k] for k in range(j))) / L[j, j]
    return L


def symmetric_eigenvalues_3x3(A):
    """Ascending eigenvalues of a symmetric 3x3 SX matrix, trigonometric closed form.

    Smooth wherever the eigenvalues are distinct (always so at the points fitted here).

    >>> ev = symmetric_eigenvalues_3x3(ca.SX(ca.DM([[2, 1, 0], [1, 2, 0], [0, 0, 5]])))
    >>> [round(float(v), 9) for v in ca.evalf(ca.vertcat(*ev)).full().ravel()]
    [1.0, 3.0, 5.0]

    Parameters
    ----------
    A : casadi.SX
        A symmetric 3 x 3 matrix.

    Returns
    -------
    list of casadi.SX
        The three eigenvalues, ascending.
    """
    p1 = A[0, 1] ** 2 + A[0, 2] ** 2 + A[1, 2] ** 2
    q = (A[0, 0] + A[1, 1] + A[2, 2]) / 3
    p2 = (A[0, 0] - q) ** 2 + (A[1, 1] - q) ** 2 + (A[2, 2] - q) ** 2 + 2 * p1
    pp = ca.sqrt(p2 / 6)
    B = (A - q * ca.SX.eye(3)) / pp
    r = ca.fmin(ca.fmax(ca.det(B) / 2, -1), 1)
    phi = ca.acos(r) / 3
    lam_max = q + 2 * pp * ca.cos(phi)
    lam_min = q + 2 * pp * ca.cos(phi + 2 * math.pi / 3)
    return [lam_min, 3 * q - lam_max - lam_min, lam_max]


def block_frequencies(K, M):
    """Ascending natural frequencies (SX) of each decoupled block: dict block -> 3 values.

    Parameters
    ----------
    K, M : casadi.SX
        Stiffness and mass matrices (6 x 6).

    Returns
    -------
    dict
        ``{block name: [omega_1, omega_2, omega_3]}`` (rad/s, SX, ascending) for each block
        of :data:`BLOCKS`.
    """
    out = {}
    for name, idx in BLOCKS.items():
        kb = K[list(idx), list(idx)]
        mb = M[list(idx), list(idx)]
        L = _chol3(mb)
        Li = ca.solve(L, ca.SX.eye(3))
        A = Li @ kb @ Li.T
        A = 0.5 * (A + A.T)
        out[name] = [ca.sqrt(v) for v in symmetric_eigenvalues_3x3(A)]
    return out


def _paper_block_values(condition: str):
    """The printed frequencies of a condition, split by block and sorted ascending."""
    vals = TABLE2[condition]
    return {
        "xz_thy": sorted(["f1", "f2", "f3"], key=lambda k: float(vals[k])),
        "y_thx_thz": sorted(["f4", "f5", "f6"], key=lambda k: float(vals[k])),
    }


@dataclass
class LayoutFit:
    """A fitted layout and Ixx with every residual and the identifiability analysis."""

    values: dict
    start: str
    objective: float
    status: str
    iterations: int
    residuals: pd.DataFrame
    singular_values: np.ndarray
    std_errors: dict
    starts: list = field(default_factory=list)

    def to_frame(self) -> pd.DataFrame:
        return self.residuals


def _layout_pump_parameters(pump: Pump, corners, centre, theta, rigidity=None):
    """Parameter vector (SX) of ``pump`` with the layout ``theta`` and optional rigidities."""
    p = ca.SX(parameter_vector(pump))
    a, h, c, pp, q, ixx = (theta[i] * LAYOUT_SCALE[i] for i in range(6))
    positions = corner_positions(a, h, c, pp, q)
    for k, spring in enumerate(list(corners) + [centre]):
        base = N_HEAD + 9 * spring
        for axis in range(3):
            p[base + 6 + axis] = positions[k][axis]
        if rigidity is not None and k < 4:
            for name, value in rigidity.items():
                p[base + ("kxx", "kyy", "kzz").index(name)] = value
    p[1] = ixx
    return p


def residual_expressions(pump: Pump, corners, centre, theta):
    """Scaled residuals (SX) and their descriptions: K entries and 18 frequencies.

    Parameters
    ----------
    pump : Pump
        The pump.
    corners : sequence of 4 int
        Indices of springs 1-4.
    centre : int
        Index of the shockloop.
    theta : casadi.SX
        The fitted ``(a, h, c, p, q, Ixx)``.

    Returns
    -------
    residuals : casadi.SX
        Residuals in half units of each printed number's last digit.
    rows : list of dict
        What each residual compares: ``quantity``, ``paper`` (the printed value), ``scale``
        (its half unit), ``kind``.
    """
    model = model_for(pump, (1,))  # its inclined springs and loads too
    K_of = model.functions["stiffness_matrix"]
    rows = []
    exprs = []
    p_base = _layout_pump_parameters(pump, corners, centre, theta)
    K = K_of(p_base)
    for i, j in FITTED_K_ENTRIES:
        key = f"K[{DOF_LABELS[i]},{DOF_LABELS[j]}]"
        pub = PUBLISHED[key]
        exprs.append((K[i, j] - pub.value) / pub.half_unit)
        rows.append(
            {"quantity": key, "paper": pub.value, "scale": pub.half_unit, "kind": "K entry"}
        )
    for cond in CONDITIONS:
        p_c = _layout_pump_parameters(pump, corners, centre, theta, CONDITION_RIGIDITY[cond])
        freqs = block_frequencies(K_of(p_c), mass_matrix_expr(p_c[0:7]))
        for block, labels in _paper_block_values(cond).items():
            for k, label in enumerate(labels):
                pub = PUBLISHED[f"table2.{cond}.{label}"]
                exprs.append((freqs[block][k] - pub.value) / pub.half_unit)
                rows.append(
                    {
                        "quantity": f"table2.{cond}.{label}",
                        "paper": pub.value,
                        "scale": pub.half_unit,
                        "kind": f"frequency ({block})",
                    }
                )
    return ca.vertcat(*exprs), rows


def fit_layout(pump: Pump, corners, centre, starts: dict[str, dict]) -> LayoutFit:
    """Least-squares fit of ``(a, h, c, p, q, Ixx)`` from each start; keep the best.

    Parameters
    ----------
    pump : Pump
        Masses and rigidities are read from it; positions and Ixx are ignored.
    corners : sequence of 4 int
        Indices of springs 1-4.
    centre : int
        Index of the shockloop.
    starts : dict
        Name -> ``{a, h, c, p, q, Ixx}`` starting values (m, kg m^2).

    Returns
    -------
    LayoutFit
        The best start's layout, Ixx, residuals and standard errors.
    """
    theta = ca.SX.sym("theta", 6)
    res, rows = residual_expressions(pump, corners, centre, theta)
    objective = ca.sumsqr(res)
    solver = ca.nlpsol("layout_fit", "ipopt", {"x": theta, "f": objective}, IPOPT_OPTIONS)
    res_f = ca.Function("residuals", [theta], [res])
    jac_f = ca.Function("residual_jacobian", [theta], [ca.jacobian(res, theta)])
    # Ixx > Ixz^2 / Izz keeps the (y, theta_x, theta_z) mass block positive definite.
    ixx_min = 1.05 * pump.mass.Ixz**2 / pump.mass.Izz + 1e-6
    lbx = np.array([-20.0, -20.0, -20.0, 0.01, 0.01, ixx_min / LAYOUT_SCALE[5]])
    ubx = np.array([0.0, 20.0, 20.0, 20.0, 20.0, 50.0])
    tried = []
    for name, start in starts.items():
        x0 = (
            np.array([start["a"], start["h"], start["c"], start["p"], start["q"], start["Ixx"]])
            / LAYOUT_SCALE
        )
        sol = solver(x0=x0, lbx=lbx, ubx=ubx)
        stats = solver.stats()
        tried.append(
            {
                "start": name,
                **{k: float(v) for k, v in zip(LAYOUT_NAMES, x0 * LAYOUT_SCALE)},
                "objective": float(sol["f"]),
                "status": stats["return_status"],
                "iterations": int(stats["iter_count"]),
                "solution": (np.asarray(sol["x"]).ravel() * LAYOUT_SCALE).tolist(),
            }
        )
    ok = [t for t in tried if t["status"] in ("Solve_Succeeded", "Solved_To_Acceptable_Level")]
    if not ok:
        raise SolverError(
            "layout fit: IPOPT failed from every start: "
            + ", ".join(f"{t['start']}: {t['status']}" for t in tried),
            status=tried[0]["status"],
        )
    best = min(ok, key=lambda t: t["objective"])
    x = np.asarray(best["solution"]) / LAYOUT_SCALE
    r = np.asarray(res_f(x)).ravel()
    J = np.asarray(jac_f(x)) / LAYOUT_SCALE[None, :]  # d(scaled residual)/d(physical value)
    frame = pd.DataFrame(rows)
    frame["ours"] = frame["paper"] + r * frame["scale"]
    frame["residual_in_half_units"] = r
    sv = np.linalg.svd(J, compute_uv=False)
    # Rounding errors are uniform within +-1 half unit: variance 1/3 in scaled units.
    cov = np.linalg.pinv(J.T @ J) / 3.0
    std = {k: float(math.sqrt(max(cov[i, i], 0.0))) for i, k in enumerate(LAYOUT_NAMES)}
    return LayoutFit(
        values=dict(zip(LAYOUT_NAMES, best["solution"])),
        start=best["start"],
        objective=best["objective"],
        status=best["status"],
        iterations=best["iterations"],
        residuals=frame,
        singular_values=sv,
        std_errors=std,
        starts=tried,
    )


def apply_layout(pump: Pump, corners, centre, values: dict, digits: int = 7) -> Pump:
    """The pump with springs moved to a fitted layout (positions rounded to ``digits``).

    Parameters
    ----------
    pump : Pump
        The pump.
    corners : sequence of 4 int
        Indices of springs 1-4.
    centre : int
        Index of the shockloop.
    values : dict
        The fitted ``a, h, c, p, q`` (m).
    digits : int
        Decimals the positions are rounded to.

    Returns
    -------
    Pump
    """
    positions = corner_positions(
        values["a_m"], values["h_m"], values["c_m"], values["p_m"], values["q_m"]
    )
    springs = list(pump.springs)
    for k, idx in enumerate(list(corners) + [centre]):
        pos = tuple(round(float(v), digits) + 0.0 for v in positions[k])
        springs[idx] = pump.springs[idx].__class__(
            name=springs[idx].name,
            position=pos,
            rigidity=springs[idx].rigidity,
            group=springs[idx].group,
            helical=springs[idx].helical,
        )
    from dataclasses import replace

    return replace(
        pump, springs=tuple(springs), mass=replace(pump.mass, Ixx=round(float(values["Ixx"]), 9))
    )


# ---------------------------------------------------------------------------- crank radius


def energy_quadratics(pump: Pump, corners) -> dict:
    """Exact quadratic ``E(R) = c0 + c1 R + c2 R^2`` of each published paper-convention energy.

    Parameters
    ----------
    pump : Pump
        The pump on its fitted layout.
    corners : sequence of 4 int
        Indices of springs 1-4.

    Returns
    -------
    dict
        ``"<condition>.KE"`` / ``"<condition>.PE"`` -> ``(c0, c1, c2)``.
    """
    model = model_for(pump, (1,))  # its inclined springs and loads too
    ke, pe = paper_energy_expr(model)
    radius = model.p[10]
    coeff = ca.Function(
        "coeff",
        [model.p],
        [
            ca.vertcat(ke, ca.jacobian(ke, radius), ca.hessian(ke, radius)[0] / 2),
            ca.vertcat(pe, ca.jacobian(pe, radius), ca.hessian(pe, radius)[0] / 2),
        ],
    )
    out = {}
    for cond in CONDITIONS:
        variant = pump
        for idx in corners:
            variant = variant.with_rigidity(pump.springs[idx].name, CONDITION_RIGIDITY[cond])
        p = parameter_vector(variant)
        p[10] = 0.0
        k_c, p_c = coeff(p)
        out[f"{cond}.KE"] = tuple(np.asarray(k_c).ravel())
        out[f"{cond}.PE"] = tuple(np.asarray(p_c).ravel())
    return out


def _interval_of_quadratic(coeffs, low: float, high: float) -> tuple[float, float]:
    """R interval with ``low <= E(R) <= high`` on the increasing branch of a quadratic E.

    ``E(R) = c0 + c1 R + c2 R^2`` with ``c2 > 0`` has its minimum at ``R* = -c1 / (2 c2)``
    (a fraction of a millimetre here: the static sag's theta_y part couples weakly to the
    piston response); the physical branch is ``R >= max(R*, 0)``. A bound below the branch's
    least energy maps to its start.
    """
    c0, c1, c2 = coeffs
    start = max(-c1 / (2 * c2), 0.0)
    e_min = c0 + c1 * start + c2 * start**2

    def root(level):
        if level <= e_min:
            return start
        return (-c1 + math.sqrt(c1**2 - 4 * c2 * (c0 - level))) / (2 * c2)

    return root(low), root(high)


@dataclass
class CrankCalibration:
    """Crank radius (and F1) consistent with the published energies."""

    crank_radius_m: float
    F1_N: float
    interval_m: tuple[float, float]
    reading: str
    intervals: pd.DataFrame
    least_squares_m: float
    consistent: dict

    def to_frame(self) -> pd.DataFrame:
        return self.intervals


def calibrate_crank_radius(pump: Pump, corners) -> CrankCalibration:
    """Infer the crank radius from the six published paper-convention energies.

    Returns the midpoint of the R interval that every published value allows under the first
    reading (truncated, then rounded) whose intersection is not empty.

    Parameters
    ----------
    pump : Pump
        The pump on its fitted layout.
    corners : sequence of 4 int
        Indices of springs 1-4.

    Returns
    -------
    CrankCalibration
        The crank radius, its interval, the reading used and the first-harmonic force.
    """
    quads = energy_quadratics(pump, corners)
    rows = []
    bounds = {"rounded": [0.0, math.inf], "truncated": [0.0, math.inf]}
    lsq_terms = []
    for key, coeffs in quads.items():
        cond, what = key.split(".")
        pub = PUBLISHED[f"table2.{cond}.{what}"]
        readings = {
            "rounded": (pub.value - pub.half_unit, pub.value + pub.half_unit),
            "truncated": (pub.value, pub.value + pub.unit_in_last_place),
        }
        row = {"quantity": f"table2.{cond}.{what}", "paper": pub.value}
        for reading, (lo, hi) in readings.items():
            r_lo, r_hi = _interval_of_quadratic(coeffs, lo, hi)
            row[f"{reading}_R_low_m"] = r_lo
            row[f"{reading}_R_high_m"] = r_hi
            bounds[reading][0] = max(bounds[reading][0], r_lo)
            bounds[reading][1] = min(bounds[reading][1], r_hi)
        r_mid = _interval_of_quadratic(coeffs, pub.value, pub.value)[0]
        reachable = _interval_of_quadratic(coeffs, pub.value, pub.value)[0] > max(
            -coeffs[1] / (2 * coeffs[2]), 0.0
        )
        row["E_static_only_J"] = coeffs[0]
        row["R_exact_m"] = r_mid if reachable else math.nan
        if reachable:
            lsq_terms.append((r_mid, pub.rel_half_unit))
        rows.append(row)
    if any(c[2] <= 0 for c in quads.values()):
        raise SolverError(
            "crank-radius calibration: an energy is not convex in R; "
            "the interval construction does not apply"
        )
    consistent = {k: bool(v[0] < v[1]) for k, v in bounds.items()}
    # weighted least squares over the six point estimates (weights: printed precision)
    w = np.array([1.0 / t[1] ** 2 for t in lsq_terms])
    r_lsq = float(np.sum(w * np.array([t[0] for t in lsq_terms])) / np.sum(w))
    reading = (
        "truncated" if consistent["truncated"] else ("rounded" if consistent["rounded"] else "none")
    )
    if reading == "none":
        interval = (math.nan, math.nan)
        radius = r_lsq
    else:
        interval = tuple(bounds[reading])
        radius = 0.5 * (interval[0] + interval[1])
    e = pump.excitation
    f1 = e.reciprocating_mass * radius * e.speed**2
    return CrankCalibration(
        crank_radius_m=radius,
        F1_N=f1,
        interval_m=interval,
        reading=reading,
        intervals=pd.DataFrame(rows),
        least_squares_m=r_lsq,
        consistent={k: (list(v) if consistent[k] else None) for k, v in bounds.items()},
    )

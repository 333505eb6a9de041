"""Model updating from measured modes: MAC pairing, weighted residuals, the IPOPT fit with
exact derivatives, covariance and identifiability.

**Pairing.** The nominal model's mass-normalised shapes read at the sensors are compared with
each measured shape by the MAC over the sensors that measured it (blank cells left out); the
assignment maximises the total MAC (``scipy.optimize.linear_sum_assignment``) and a pair below
``min_mac`` is left unpaired and reported, never paired by order.

**Residuals** (each divided by its standard deviation, so ``r`` is dimensionless):

* frequency: ``(f_k - f_meas) / sd`` with ``sd = sd_Hz`` where given, else
  ``frequency_pct / 100 * f_meas`` (``noise`` setting);
* shape: with ``u`` the measured shape over its sensors scaled to unit length and ``y`` the
  model's shape there, ``(u - MSF y) / shape_sd`` with the modal scale factor
  ``MSF = (y . u) / (y . y)`` (scale and sign free: ``|u - MSF y|^2 = 1 - MAC``).

**Formulation: eigenpairs as NLP variables** (not the eigenvalue-derivative formula). For each
paired mode, ``lambda_k`` and ``phi_k`` are variables with the equality constraints
``(K(p) - lambda_k M(p)) phi_k = 0`` and ``phi_k^T M phi_k = 1``; the objective
``1/2 |r|^2`` and the constraints are CasADi SX expressions of the parameters through the
:func:`~casadi_model.assembly.model_for` model, so IPOPT gets the exact gradient, Jacobian and
Hessian of the Lagrangian. Why: CasADi has no symbolic eigendecomposition, so the derivative
formula ``dlambda/dp = phi^T (dK/dp - lambda dM/dp) phi`` would give exact first derivatives
only, with shape derivatives (Nelson's method) and second derivatives by hand or by
Gauss-Newton; the lifted problem is small and sparse (7 equations per mode) and needs no
eigensolve inside the iterations. The eigenpairs IPOPT returns are checked against a numeric
eigensolve of the updated pump (:func:`eigen_check`).

**Uncertainty.** ``J`` is the total derivative of the weighted residuals with respect to the
parameters at the optimum (implicit-function theorem on the eigen-equations, exact), the
covariance ``s^2 (J^T J)^-1`` with ``s^2 = 1`` when every frequency has its ``sd_Hz`` (weights
known), else the residual variance ``|r|^2 / (m - n)``; 95 % intervals with Student's t
(``m - n`` degrees of freedom) or the normal quantile. Identifiability from the singular values
of ``J`` with columns scaled by each parameter's bound span: a direction whose standard
deviation exceeds its span is not identifiable; a parameter whose interval is wider than its
bounds is named not identifiable.

Examples
--------
>>> u = np.array([[1.0, 0.0], [0.0, 1.0], [np.nan, 0.0]])
>>> shape_mac(u, np.array([[2.0, 0.1], [0.0, 1.0], [5.0, 0.0]])).round(3).tolist()
[[1.0, 0.01], [0.0, 0.99]]
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from .assembly import parameter_vector
from .errors import SolverError
from .lazy import lazy_module
from .modal import eigenmodes
from .sensors import sensor_matrix, sensor_matrix_expr
from .update_parameters import (
    COG_KEYS,
    apply_parameters,
    cog_offset,
    model_for_update,
    parameter_map,
)

optimize = lazy_module("scipy.optimize")
stats = lazy_module("scipy.stats")

IPOPT_UPDATE_OPTIONS = {
    "ipopt.tol": 1e-10,
    "ipopt.acceptable_tol": 1e-8,
    "ipopt.constr_viol_tol": 1e-10,
    "ipopt.max_iter": 300,
    "ipopt.mu_strategy": "adaptive",
    "ipopt.hessian_approximation": "exact",
    "ipopt.bound_relax_factor": 0.0,
    "ipopt.honor_original_bounds": "yes",
    "ipopt.nlp_scaling_method": "none",
    "ipopt.print_level": 0,
    "ipopt.sb": "yes",
    "print_time": False,
}
SUCCESS = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


def shape_mac(measured, model) -> np.ndarray:
    """MAC (k_measured x k_model) over the sensors each measured shape has (NaN = blank).

    Parameters
    ----------
    measured : (n_sensors, k) array, NaN where not measured
    model : (n_sensors, j) array

    Returns
    -------
    numpy.ndarray, shape (k, j)
        MAC (0..1) of each measured shape (row) with each model shape (column); 0 where either
        shape is zero over the sensors.
    """
    measured, model = np.asarray(measured, float), np.asarray(model, float)
    out = np.zeros((measured.shape[1], model.shape[1]))
    for k in range(measured.shape[1]):
        mask = np.isfinite(measured[:, k])
        u, Y = measured[mask, k], model[mask]
        den = (u @ u) * np.einsum("ij,ij->j", Y, Y)
        out[k] = np.where(den > 0, (u @ Y) ** 2 / np.where(den > 0, den, 1.0), 0.0)
    return out


@dataclass(frozen=True)
class Pairing:
    """Measured modes paired with model modes.

    Attributes
    ----------
    measured : list of int, positions in the measured table of the paired modes
    model : list of int, the model mode (0-based, ascending frequency) of each pair
    mac : (k_measured, 6) MAC matrix
    unpaired : list of int, positions of measured modes left unpaired
    """

    measured: list
    model: list
    mac: np.ndarray
    unpaired: list


def pair_modes(measured_shapes, model_shapes, min_mac: float) -> Pairing:
    """Pair measured and model modes by MAC (best total), unpaired below ``min_mac``.

    Parameters
    ----------
    measured_shapes : (n_sensors, k) array_like
        Measured shapes at the sensors, NaN where not measured.
    model_shapes : (n_sensors, j) array_like
        Model shapes at the same sensors.
    min_mac : float
        The smallest MAC (0..1) a pair may have.

    Returns
    -------
    Pairing
        The pairs (the assignment of largest total MAC), the MAC matrix and the unpaired
        measured modes.

    Examples
    --------
    >>> p = pair_modes(np.eye(3)[:, :2], np.eye(3)[:, [1, 0, 2]], 0.8)
    >>> p.measured, p.model, p.unpaired
    ([0, 1], [1, 0], [])
    """
    mac = shape_mac(measured_shapes, model_shapes)
    rows, cols = optimize.linear_sum_assignment(-mac)
    keep = [(r, c) for r, c in zip(rows, cols) if mac[r, c] >= min_mac]
    paired = {r for r, _ in keep}
    unpaired = [r for r in range(mac.shape[0]) if r not in paired]
    return Pairing([int(r) for r, _ in keep], [int(c) for _, c in keep], mac, unpaired)


@dataclass(frozen=True)
class Weights:
    """Standard deviations of the data: per fitted mode (Hz) and of a unit-shape entry."""

    sd_Hz: np.ndarray
    shape_sd: float
    known: bool  # every frequency had its own sd_Hz


def weights_of(measured, frequency_pct: float, shape_sd: float) -> Weights:
    """``sd_Hz`` where given, else ``frequency_pct`` % of the measured frequency.

    Parameters
    ----------
    measured : casadi_model.measured.MeasuredModes
        The measured modes (``f_Hz``, ``sd_Hz`` NaN where not given, ``has_sd``).
    frequency_pct : float
        The frequency standard deviation (% of the measured frequency) where no ``sd_Hz``.
    shape_sd : float
        Standard deviation of one entry of a unit-length shape (-).

    Returns
    -------
    Weights
        ``sd_Hz`` per mode (Hz), ``shape_sd`` and ``known`` (every mode had its ``sd_Hz``).
    """
    sd = np.where(np.isfinite(measured.sd_Hz), measured.sd_Hz, measured.f_Hz * frequency_pct / 100)
    return Weights(sd, float(shape_sd), measured.has_sd)


def unit_shapes(shapes) -> list:
    """Each measured shape over its measured sensors, scaled to unit length, and its mask.

    Parameters
    ----------
    shapes : numpy.ndarray, shape (n_sensors, k)
        Measured shapes, NaN where not measured.

    Returns
    -------
    list of tuple
        Per shape ``(mask, u)``: the boolean mask of the measured sensors and the unit-length
        shape over them.
    """
    out = []
    for k in range(shapes.shape[1]):
        mask = np.isfinite(shapes[:, k])
        u = shapes[mask, k]
        out.append((mask, u / np.linalg.norm(u)))
    return out


def residual_exprs(freq, phis, S, targets, weights):
    """The weighted residual vector (SX) from model frequencies (Hz), shapes and ``S``.

    Parameters
    ----------
    freq : sequence of casadi.SX
        Model frequencies of the paired modes (Hz).
    phis : sequence of casadi.SX
        Model shapes of the paired modes (6-vectors at the CoM).
    S : casadi.SX, shape (n_sensors, 6)
        The sensor matrix.
    targets : dict
        ``f_Hz`` (measured frequencies, Hz) and ``shapes`` (:func:`unit_shapes` of the measured
        shapes).
    weights : Weights
        The standard deviations dividing each residual.

    Returns
    -------
    casadi.SX
        Column of the frequency residuals then each mode's shape residuals (dimensionless).
    """
    parts = []
    for k, f in enumerate(freq):
        parts.append((f - targets["f_Hz"][k]) / weights.sd_Hz[k])
    for k, phi in enumerate(phis):
        mask, u = targets["shapes"][k]
        y = (S @ phi)[np.flatnonzero(mask).tolist()]
        msf = ca.dot(y, ca.DM(u)) / ca.dot(y, y)
        parts.append((ca.DM(u) - msf * y) / weights.shape_sd)
    return ca.vertcat(*parts)


class UpdateProblem:
    """The lifted updating NLP for one pump, parameter set, sensor set and paired modes.

    Parameters
    ----------
    pump : Pump
    params : list of UpdateParameter
    sensors : sequence of Sensor
    measured : MeasuredModes
        The fitted modes only (held-out modes removed), in pairing order.
    model_modes : list of int
        The nominal model mode paired with each fitted measured mode.
    weights : Weights
    """

    def __init__(self, pump, params, sensors, measured, model_modes, weights):
        self.pump, self.params, self.sensors = pump, params, sensors
        self.measured, self.model_modes, self.weights = measured, list(model_modes), weights
        A, self.theta0, inclined = parameter_map(pump, params)
        self.model = model_for_update(pump, inclined)
        self.p0 = parameter_vector(pump)
        self.lower = np.array([p.lower for p in params])
        self.span = np.array([p.span for p in params])
        nominal = eigenmodes(
            self.model.evaluate("stiffness_matrix", self.p0),
            self.model.evaluate("mass_matrix", self.p0),
        )
        self.nominal = nominal
        self.lam0 = nominal.omega_rad_s[self.model_modes] ** 2
        self.D = 1.0 / np.sqrt(np.diag(nominal.mass_matrix))
        self._build(A)

    def _build(self, A):
        n, k = len(self.params), len(self.model_modes)
        z = ca.SX.sym("z", n)
        theta = self.lower + z * self.span
        p = self.p0 + ca.mtimes(ca.DM(A), theta - self.theta0)
        K = self.model.function("stiffness_matrix")(p)
        M = self.model.function("mass_matrix")(p)
        ell = ca.SX.sym("ell", k)
        psi = ca.SX.sym("psi", 6, k)
        D = ca.DM(np.diag(self.D))
        offset = [0, 0, 0]
        for j, par in enumerate(self.params):
            if par.key in COG_KEYS:
                offset[COG_KEYS.index(par.key)] = theta[j]
        off = ca.vertcat(*offset)
        S = sensor_matrix_expr(
            [ca.DM(s.point) - off for s in self.sensors], [ca.DM(s.direction) for s in self.sensors]
        )
        g, phis, freq = [], [], []
        for r in range(k):
            lam = self.lam0[r] * ell[r]
            phi = D @ psi[:, r]
            g.append(D @ ((K - lam * M) @ phi) / self.lam0[r])
            g.append(ca.bilin(M, phi, phi) - 1)
            phis.append(phi)
            freq.append(ca.sqrt(lam) / (2 * np.pi))
        targets = {"f_Hz": self.measured.f_Hz, "shapes": unit_shapes(self.measured.shapes)}
        r_expr = residual_exprs(freq, phis, S, targets, self.weights)
        x = ca.vertcat(ca.vec(ell), ca.vec(psi))
        self.n_residuals = int(r_expr.shape[0])
        self.fun = ca.Function("update", [z, x], [r_expr, ca.vertcat(*g)], ["z", "x"], ["r", "g"])
        self.jac = ca.Function(
            "update_jac",
            [z, x],
            [ca.jacobian(r_expr, z), ca.jacobian(r_expr, x)]
            + [ca.jacobian(ca.vertcat(*g), z), ca.jacobian(ca.vertcat(*g), x)],
        )
        nlp = {"x": ca.vertcat(z, x), "f": 0.5 * ca.sumsqr(r_expr), "g": ca.vertcat(*g)}
        self.solver = ca.nlpsol("update", "ipopt", nlp, dict(IPOPT_UPDATE_OPTIONS))
        self.n_z, self.n_x = n, int(x.shape[0])

    def x_start(self) -> np.ndarray:
        """Eigen-variables of the nominal model: ``ell = 1``, ``psi = phi / D``."""
        psi = self.nominal.shapes[:, self.model_modes] / self.D[:, None]
        return np.concatenate([np.ones(len(self.model_modes)), psi.T.ravel()])

    def residuals_at(self, theta, x=None) -> np.ndarray:
        """Weighted residuals at ``theta`` (the nominal eigen-variables unless ``x``)."""
        z = (np.asarray(theta, float) - self.lower) / self.span
        return np.asarray(self.fun(z, self.x_start() if x is None else x)[0]).ravel()

    def solve(self):
        """IPOPT from the nominal pump; returns :class:`Fit` (raises SolverError on failure)."""
        z0 = (self.theta0 - self.lower) / self.span
        w0 = np.concatenate([z0, self.x_start()])
        lbx = np.concatenate([np.zeros(self.n_z), np.full(self.n_x, -np.inf)])
        ubx = np.concatenate([np.ones(self.n_z), np.full(self.n_x, np.inf)])
        lbx[self.n_z : self.n_z + len(self.model_modes)] = 1e-6
        ng = 7 * len(self.model_modes)
        sol = self.solver(x0=w0, lbx=lbx, ubx=ubx, lbg=np.zeros(ng), ubg=np.zeros(ng))
        st = self.solver.stats()
        if st["return_status"] not in SUCCESS:
            raise SolverError(
                f"model update: IPOPT did not converge ({st['return_status']})",
                status=st["return_status"],
            )
        w = np.asarray(sol["x"]).ravel()
        z, x = w[: self.n_z], w[self.n_z :]
        return self.fit_at(z, x, st["return_status"], int(st["iter_count"]), sol)

    def fit_at(self, z, x, status, iterations, sol) -> Fit:
        """The :class:`Fit` at scaled ``z`` and eigen-variables ``x``."""
        r, g = (np.asarray(v).ravel() for v in self.fun(z, x))
        k = len(self.model_modes)
        lam = self.lam0 * x[:k]
        phi = self.D[:, None] * x[k:].reshape(k, 6).T
        return Fit(
            theta=self.lower + z * self.span,
            z=z,
            x=x,
            residuals=r,
            constraint_violation=float(np.abs(g).max()),
            f_Hz=np.sqrt(lam) / (2 * np.pi),
            shapes=phi,
            status=status,
            iterations=iterations,
            multipliers=np.asarray(sol["lam_x"]).ravel()[: self.n_z],
        )

    def jacobian(self, fit) -> np.ndarray:
        """``dr/dtheta`` (m x n, per SI unit of each parameter): exact, through the
        eigen-equations by the implicit-function theorem."""
        rz, rx, gz, gx = (np.asarray(v) for v in self.jac(fit.z, fit.x))
        dx = -np.linalg.solve(gx, gz)
        return (rz + rx @ dx) / self.span


@dataclass(frozen=True)
class Fit:
    """The optimum of the updating NLP (``theta`` in SI, ``f_Hz`` and ``shapes`` of the
    paired modes, the weighted ``residuals``)."""

    theta: np.ndarray
    z: np.ndarray
    x: np.ndarray
    residuals: np.ndarray
    constraint_violation: float
    f_Hz: np.ndarray
    shapes: np.ndarray
    status: str
    iterations: int
    multipliers: np.ndarray


def projected_gradient(J, r, z, span) -> float:
    """Largest first-order optimality violation of ``1/2 |r|^2`` over the box, in scaled
    variables: the gradient itself inside, its wrong-signed part at an active bound.

    Parameters
    ----------
    J : numpy.ndarray, shape (m, n)
        ``dr/dtheta`` (per SI unit of each parameter).
    r : numpy.ndarray, shape (m,)
        The weighted residuals.
    z : numpy.ndarray, shape (n,)
        Scaled parameters (0..1 over each parameter's bounds).
    span : numpy.ndarray, shape (n,)
        Width of each parameter's bounds (SI).

    Returns
    -------
    float
        The largest violation (dimensionless; 0 at a first-order optimum).
    """
    g = (J * span).T @ r
    at_lower, at_upper = z <= 1e-9, z >= 1 - 1e-9
    viol = np.where(at_lower, np.minimum(g, 0.0), np.where(at_upper, np.maximum(g, 0.0), g))
    return float(np.abs(viol).max()) if viol.size else 0.0


@dataclass(frozen=True)
class Uncertainty:
    """Covariance and identifiability of the updated parameters."""

    sd: np.ndarray
    ci95: np.ndarray  # (n, 2)
    variance_factor: float
    variance: str  # "known" or "estimated"
    singular_values: np.ndarray
    rank: int
    null_combinations: list
    identifiable: np.ndarray
    dof: int


def uncertainty(J, r, theta, params, known: bool) -> Uncertainty:
    """Covariance ``s^2 (J^T J)^+``, 95 % intervals, singular values and the combinations of
    parameters the data cannot tell apart (see the module docstring).

    Parameters
    ----------
    J : numpy.ndarray, shape (m, n)
        ``dr/dtheta`` at the optimum (per SI unit of each parameter).
    r : numpy.ndarray, shape (m,)
        The weighted residuals at the optimum.
    theta : numpy.ndarray, shape (n,)
        The updated parameters (SI).
    params : sequence of casadi_model.update_parameters.UpdateParameter
        The parameters (their ``span`` and ``name``).
    known : bool
        Whether the standard deviations are known (variance factor 1) or estimated from ``r``.

    Returns
    -------
    Uncertainty
        Standard deviations and 95 % intervals (SI), the variance factor, singular values, rank,
        the unidentifiable combinations and the residual degrees of freedom.
    """
    m, n = J.shape
    dof = m - n
    s2 = 1.0 if known or dof <= 0 else float(r @ r / dof)
    span = np.array([p.span for p in params])
    Js = J * span
    sv, V = np.linalg.svd(Js, full_matrices=False)[1:]
    tiny = sv <= 1e-13 * max(sv.max(), 1e-300)
    inv = np.where(tiny, 0.0, 1.0 / np.where(tiny, 1.0, sv) ** 2)
    cov = s2 * (V.T * inv) @ V  # of the span-scaled parameters
    sd = np.sqrt(np.diag(cov)) * span
    for i in np.flatnonzero(tiny):
        sd[np.abs(V[i]) > 1e-6] = np.inf
    ok = ~tiny & (np.sqrt(s2 * inv) < 1.0)  # a direction known better than one span
    combos = []
    for i in np.flatnonzero(~ok):
        v = V[i] / np.abs(V[i]).max()
        combos.append(" ".join(f"{c:+.2f} {p.name}" for c, p in zip(v, params) if abs(c) > 0.2))
    q = float(stats.t.ppf(0.975, dof)) if (not known and dof > 0) else 1.959963984540054
    ci = np.column_stack([theta - q * sd, theta + q * sd])
    identifiable = (ci[:, 1] - ci[:, 0]) <= span
    return Uncertainty(sd, ci, s2, "known" if known else "estimated", sv, int(ok.sum()),
                       combos, identifiable, dof)  # fmt: skip


def model_modes_at_sensors(pump, sensors, offset=(0.0, 0.0, 0.0)):
    """``(modal, shapes at the sensors (n_sensors, 6))`` of a pump (numeric eigensolve of
    the Functions' M and K).

    Parameters
    ----------
    pump : casadi_model.pump.Pump
        The pump.
    sensors : sequence of casadi_model.sensors.Sensor
        The sensors.
    offset : (3,) array_like
        A shift of the centre of mass (m): sensor points are measured from it.

    Returns
    -------
    modal : casadi_model.modal.ModalResult
        The pump's modes.
    shapes : numpy.ndarray, shape (n_sensors, 6)
        The mass-normalised shapes read at the sensors.
    """
    from .response import modal_of

    modal = modal_of(pump)
    return modal, sensor_matrix(sensors, offset) @ modal.shapes


def eigen_check(problem, fit) -> float:
    """Largest relative difference between the NLP's eigenfrequencies and the numeric
    eigensolve of the updated pump (modes matched by mass-weighted MAC).

    Parameters
    ----------
    problem : UpdateProblem
        The updating problem solved.
    fit : Fit
        Its optimum.

    Returns
    -------
    float
        The largest ``|f_eig / f_nlp - 1|`` over the paired modes (-).
    """
    from .modal import mac

    updated = apply_parameters(problem.pump, problem.params, fit.theta)
    modal = model_modes_at_sensors(updated, problem.sensors)[0]
    match = np.argmax(mac(fit.shapes, modal.shapes, modal.mass_matrix), axis=1)
    return float(np.max(np.abs(modal.f_Hz[match] / fit.f_Hz - 1.0)))


def sensitivity_of_modes(pump, params, theta) -> np.ndarray:
    """``d ln f_j / d ln |theta_i|`` ... as ``(6, n)`` the relative change of every model
    frequency per relative change of each parameter (``theta`` SI; cog offsets per metre).

    Parameters
    ----------
    pump : casadi_model.pump.Pump
        The nominal pump.
    params : sequence of casadi_model.update_parameters.UpdateParameter
        The parameters.
    theta : numpy.ndarray, shape (n,)
        Parameter values (SI) at which the sensitivity is taken.

    Returns
    -------
    numpy.ndarray, shape (6, n)
        Relative frequency change per relative parameter change (per metre for a parameter at 0,
        such as a cog offset).
    """
    A, _, inclined = parameter_map(pump, params)
    model = model_for_update(pump, inclined)
    updated = apply_parameters(pump, params, theta)
    p = parameter_vector(updated)
    jk = ca.Function("dk", [model.p], [ca.jacobian(ca.vec(model.K), model.p)])
    jm = ca.Function("dm", [model.p], [ca.jacobian(ca.vec(model.M), model.p)])
    dK = (np.asarray(jk(p)) @ A).reshape(6, 6, -1, order="F")
    dM = (np.asarray(jm(p)) @ A).reshape(6, 6, -1, order="F")
    modal = eigenmodes(model.evaluate("stiffness_matrix", p), model.evaluate("mass_matrix", p))
    lam, phi = modal.omega_rad_s**2, modal.shapes
    out = np.zeros((6, len(params)))
    for j in range(6):
        dl = np.einsum("a,abn,b->n", phi[:, j], dK - lam[j] * dM, phi[:, j])
        scale = np.where(np.abs(theta) > 0, np.abs(theta), 1.0)
        out[j] = 0.5 * dl / lam[j] * scale if lam[j] > 0 else 0.0
    return out


def eigensolve_residuals(pump, params, sensors, measured, theta, weights) -> np.ndarray:
    """The weighted residuals of :func:`residual_exprs` computed independently of the NLP: a
    numeric eigensolve of the pump at ``theta`` (SI), each measured mode matched to the model
    mode of largest MAC at the sensors (the cross-check of the tests and the residuals scipy's
    ``least_squares`` is given in ``make bench``).

    Parameters
    ----------
    pump : casadi_model.pump.Pump
        The nominal pump.
    params : sequence of casadi_model.update_parameters.UpdateParameter
        The parameters.
    sensors : sequence of casadi_model.sensors.Sensor
        The sensors of the measured shapes.
    measured : casadi_model.measured.MeasuredModes
        The fitted measured modes.
    theta : numpy.ndarray, shape (n,)
        Parameter values (SI).
    weights : Weights
        The standard deviations of the data.

    Returns
    -------
    numpy.ndarray
        Frequency residuals then each mode's shape residuals (dimensionless).
    """
    updated = apply_parameters(pump, params, theta)
    modal, shapes = model_modes_at_sensors(updated, sensors, cog_offset(params, theta))
    mac = shape_mac(measured.shapes, shapes)
    out_f, out_s = [], []
    for k in range(measured.f_Hz.size):
        j = int(np.argmax(mac[k]))
        out_f.append((modal.f_Hz[j] - measured.f_Hz[k]) / weights.sd_Hz[k])
        mask = np.isfinite(measured.shapes[:, k])
        u = measured.shapes[mask, k] / np.linalg.norm(measured.shapes[mask, k])
        y = shapes[mask, j]
        out_s.append((u - (y @ u) / (y @ y) * y) / weights.shape_sd)
    return np.concatenate([out_f, *out_s])

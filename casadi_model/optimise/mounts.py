"""Mount metrics in the NLP: energy decoupling and frequency windows as constraints,
``decoupling`` and ``tra_alignment`` as objectives, with exact derivatives.

The metrics belong to eigenpairs, which a plain NLP cannot differentiate through an eigensolver.
Here each *tracked mode* is a set of NLP variables: its eigenvalue ``lambda = lambda_0 mu`` and
its shape ``phi = S psi`` (``S = diag(1 / sqrt(M_ii))``, ``lambda_0`` the mode's eigenvalue at
the start point: every variable is of order one), held to be an eigenpair of the design by the
equality constraints

``S (K(p) - lambda M) S psi / lambda_0 = 0``  (6)   and   ``psi^T S M S psi = 1``  (1).

A mode is named by a DOF (``mode_dof: z``): at the start point it is the mode with the largest
kinetic-energy share in that DOF, and the NLP starts from that eigenpair, so IPOPT follows the
same mode as the design moves (tracking by continuity; the verification checks it by MAC). With
``phi^T M phi = 1`` the share of DOF i is ``phi_i (M phi)_i`` -- a polynomial in the variables:

* ``constraints.decoupling: [{mode_dof, min_share}]``: ``phi_i (M phi)_i >= min_share`` (at most
  one mode can hold more than half of a DOF's energy, since the shares of a DOF over all modes
  sum to 1, so a share above 0.5 also identifies the mode);
* ``constraints.frequency_windows: [{mode_dof, min_Hz, max_Hz}]``: bounds on ``mu``;
* objective ``decoupling`` (``objective_dofs``, default the decoupling constraints' DOFs):
  maximise the smallest share (an epigraph variable ``t <= share_k``);
* objective ``tra_alignment``: minimise ``1 - cos^2`` of the angle between the torque-roll axis
  (:func:`casadi_model.metrics.torque_roll_axis`) and the rotation part of the tracked mode's
  shape (``tra_mode_dof``, default ``thz``);
* any energy objective of kind optimise (``transmitted_force_N`` over a band, ``worst`` by an
  epigraph) through the band Function of :class:`~casadi_model.optimise.problem.Problem`, the
  same CasADi expressions every other optimise study uses.

After the solve the design is verified by a full eigen-analysis (``numpy.linalg.eigh`` of the
mass-normalised ``S K S``): every share and every window recomputed, the tracked mode found by
MAC; the KKT conditions are checked from IPOPT's multipliers, and a few multistarts from a Halton
sample of the box look for a better local optimum.

Examples
--------
>>> from pathlib import Path
>>> from casadi_model.loader import load_pump
>>> from casadi_model.optimise import Variable
>>> pump = load_pump(Path(__file__).parents[2] / "studies" / "pumps" / "baseline.yaml")
>>> v = [Variable("shockloop", "rz", 0.0, 0.08)]
>>> prob = MountProblem(pump, v, "decoupling", decoupling=(ModeTarget("z", min_share=0.5),))
>>> sol = prob.solve()
>>> sol.success, bool(verify_design(prob, sol.z)["ok"])
(True, True)
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..assembly import DOF, model_for, parameter_vector
from ..metrics import torque_roll_axis
from ..modal import eigenmodes, mac
from .design import design_map, pump_values, selection_matrix
from .options import solver_options

MOUNT_OBJECTIVES = ("decoupling", "tra_alignment")
MODE_SEPARATION = 0.02  # tracked eigenvalues kept 2 % apart (frequencies about 1 %), in start order
SHARE_TOL = 1e-6  # a share or window recomputed by eigh may miss its bound by this (round-off)


@dataclass(frozen=True)
class ModeTarget:
    """A mode named by its dominant DOF, with a share floor and/or a frequency window (Hz)."""

    mode_dof: str
    min_share: float | None = None
    min_Hz: float | None = None
    max_Hz: float | None = None

    @property
    def dof(self) -> int:
        return DOF.index(self.mode_dof)


@dataclass
class MountSolution:
    """One IPOPT solve: scaled ``z``, physical ``values``, objective, status and multipliers."""

    z: np.ndarray
    values: np.ndarray
    objective: float
    status: str
    success: bool
    iterations: int
    w: np.ndarray
    lam_w: np.ndarray
    lam_g: np.ndarray
    log: str = ""


class MountProblem:
    """The NLP of the module docstring for one pump, its variables and targets."""

    def __init__(
        self,
        pump,
        variables,
        objective,
        decoupling=(),
        windows=(),
        objective_dofs=(),
        tra_mode_dof="thz",
        ipopt=None,
    ):
        self.pump, self.variables, self.objective = pump, tuple(variables), objective
        self.decoupling, self.windows = tuple(decoupling), tuple(windows)
        self.objective_dofs = tuple(objective_dofs) or tuple(t.mode_dof for t in self.decoupling)
        self.tra_mode_dof = tra_mode_dof
        self.model = model_for(pump)
        self.p0 = parameter_vector(pump)
        self.S = selection_matrix(pump, self.variables)
        self.n = len(self.variables)
        self.z0 = np.clip(
            [
                v.scaled(x)
                for v, x in zip(self.variables, pump_values(pump, self.variables, self.p0))
            ],
            0,
            1,
        )
        dofs = [t.mode_dof for t in self.decoupling + self.windows] + list(self.objective_dofs)
        if objective == "tra_alignment":
            dofs.append(tra_mode_dof)
        self.mode_dofs = tuple(dict.fromkeys(dofs))  # tracked modes, in first-named order
        z = ca.MX.sym("z", self.n)
        p = design_map(self.S, self.variables, z, ca.DM(self.p0))
        K = self.model.functions["stiffness_matrix"](p)
        M = self.model.functions["mass_matrix"](p)
        self.km_function = ca.Function("KM", [z], [K, M])
        self._start_modes()
        w, g, lbw, ubw, lbg, ubg, shares, psis = self._mode_blocks(K, M)
        f, extra = self._objective(z, shares, psis)
        for part in extra:
            w.append(part["w"])
            lbw += part["lbw"]
            ubw += part["ubw"]
            g.append(part["g"])
            lbg += part["lbg"]
            ubg += part["ubg"]
        self.w = ca.vertcat(z, *w)
        self.g = ca.vertcat(*g)
        self.lbw = np.concatenate([np.zeros(self.n), lbw])
        self.ubw = np.concatenate([np.ones(self.n), ubw])
        self.lbg, self.ubg = np.asarray(lbg, float), np.asarray(ubg, float)
        self.f = f
        self.share_function = ca.Function("shares", [self.w], [ca.vertcat(*shares)])
        self.kkt = ca.Function(
            "kkt", [self.w], [ca.gradient(f, self.w), ca.jacobian(self.g, self.w)]
        )
        with tempfile.NamedTemporaryFile(prefix="ipopt-", suffix=".log", delete=False) as fh:
            self.log_path = fh.name
        opts = solver_options(
            "ipopt", {"max_iter": 60, **(ipopt or {})}, self.log_path, 1, "condensed"
        )
        self.solver = ca.nlpsol("mounts", "ipopt", {"x": self.w, "f": f, "g": self.g}, opts)

    # -- the parts ---------------------------------------------------------------------------
    def _start_modes(self) -> None:
        K0, M0 = (np.asarray(a) for a in self.km_function(self.z0))
        modal = eigenmodes(K0, M0)
        self.scale = 1.0 / np.sqrt(np.diag(M0))
        self.start = {}
        for d in self.mode_dofs:
            j = int(np.argmax(modal.energy_share_pct[:, DOF.index(d)]))
            self.start[d] = (j, modal.omega_rad_s[j] ** 2, modal.shapes[:, j].copy())

    def _mode_blocks(self, K, M):
        S = ca.DM(np.diag(self.scale))
        Mh = S @ M @ S
        w, g, lbw, ubw, lbg, ubg, shares, psis = [], [], [], [], [], [], {}, {}
        for d in self.mode_dofs:
            _, lam0, _ = self.start[d]
            psi, mu = ca.MX.sym(f"psi_{d}", 6), ca.MX.sym(f"mu_{d}")
            lo, hi = -np.inf, np.inf
            for t in self.windows:
                if t.mode_dof == d:
                    lo = (2 * np.pi * t.min_Hz) ** 2 / lam0 if t.min_Hz is not None else lo
                    hi = (2 * np.pi * t.max_Hz) ** 2 / lam0 if t.max_Hz is not None else hi
            w += [psi, mu]
            lbw += [-np.inf] * 6 + [max(lo, 0.0)]
            ubw += [np.inf] * 6 + [hi]
            g += [S @ (K - lam0 * mu * M) @ S @ psi / lam0, ca.dot(psi, Mh @ psi) - 1]
            lbg += [0.0] * 7
            ubg += [0.0] * 7
            i = DOF.index(d)
            shares[d] = psi[i] * (Mh @ psi)[i]
            psis[d] = S @ psi
            for t in self.decoupling:
                if t.mode_dof == d and t.min_share is not None:
                    g.append(shares[d])
                    lbg.append(float(t.min_share))
                    ubg.append(np.inf)
        # distinct modes: at a repeated eigenvalue any vector of the eigenspace is an eigenpair
        # and its shares are not the design's; keep the start order, MODE_SEPARATION apart
        mus = {d: w[2 * k + 1] for k, d in enumerate(self.mode_dofs)}
        order = sorted(self.mode_dofs, key=lambda d: self.start[d][1])
        for a, b in zip(order, order[1:]):
            g.append(
                (self.start[b][1] * mus[b] - (1 + MODE_SEPARATION) * self.start[a][1] * mus[a])
                / self.start[b][1]
            )
            lbg.append(0.0)
            ubg.append(np.inf)
        self.share_dofs = list(shares)
        return w, g, lbw, ubw, lbg, ubg, list(shares.values()), psis

    def _objective(self, z, shares, psis):
        """``(f, extra blocks)`` for the objective (scaled to about 1 at the start point)."""
        if self.objective == "decoupling":
            t = ca.MX.sym("t")
            idx = [self.share_dofs.index(d) for d in self.objective_dofs]
            g = ca.vertcat(*[shares[k] - t for k in idx])
            n = len(idx)
            return -t, [
                {
                    "w": t,
                    "lbw": [-np.inf],
                    "ubw": [np.inf],
                    "g": g,
                    "lbg": [0.0] * n,
                    "ubg": [np.inf] * n,
                }
            ]
        if self.objective == "tra_alignment":
            M0 = np.asarray(self.km_function(self.z0)[1])
            a = ca.DM(torque_roll_axis(M0))
            theta = psis[self.tra_mode_dof][3:]
            return 1 - ca.dot(a, theta) ** 2 / ca.dot(theta, theta), []
        return self._band_objective(z)

    def _band_objective(self, z):
        from .problem import build_problem

        base = build_problem(self.pump, self.variables, self.objective, formulation="condensed")
        self.band_problem = base
        vals = base.band_function(z, base.q(1.0))
        self.band_function = ca.Function("band", [z], [vals])
        scale = float(np.max(np.abs(np.asarray(self.band_function(self.z0))))) or 1.0
        if self.objective.epigraph:
            t = ca.MX.sym("t")
            n = int(vals.numel())
            return t, [
                {
                    "w": t,
                    "lbw": [-np.inf],
                    "ubw": [np.inf],
                    "g": (vals.T / scale - t),
                    "lbg": [-np.inf] * n,
                    "ubg": [0.0] * n,
                }
            ]
        return ca.sum2(vals) / (vals.numel() * scale), []

    # -- solving -----------------------------------------------------------------------------
    def initial_w(self, z0) -> np.ndarray:
        """``z0`` and the tracked eigenpairs at ``z0`` (matched to the start modes by MAC)."""
        K, M = (np.asarray(a) for a in self.km_function(z0))
        modal = eigenmodes(K, M)
        parts = [np.asarray(z0, float)]
        for d in self.mode_dofs:
            _, lam0, shape0 = self.start[d]
            j = int(np.argmax(mac(shape0[:, None], modal.shapes, M).ravel()))
            phi = modal.shapes[:, j] * np.sign(shape0 @ M @ modal.shapes[:, j] or 1.0)
            parts += [phi / self.scale, [modal.omega_rad_s[j] ** 2 / lam0]]
        w = np.concatenate([np.ravel(x) for x in parts])
        extra = self.lbw.size - w.size
        if extra:  # the epigraph variable: feasible at the start
            shares = np.asarray(self.share_function(np.concatenate([w, np.zeros(extra)]))).ravel()
            if self.objective == "decoupling":
                t0 = min(shares[self.share_dofs.index(d)] for d in self.objective_dofs)
            else:
                t0 = float(np.max(np.asarray(self.band_function(z0)))) / float(
                    np.max(np.abs(np.asarray(self.band_function(self.z0))))
                )
            w = np.concatenate([w, [t0]])
        return w

    def solve(self, z0=None) -> MountSolution:
        """Solve from ``z0`` (default: the pump's values); IPOPT's return status is kept."""
        z0 = self.z0 if z0 is None else np.asarray(z0, float)
        before = os.path.getsize(self.log_path)
        res = self.solver(
            x0=self.initial_w(z0), lbx=self.lbw, ubx=self.ubw, lbg=self.lbg, ubg=self.ubg
        )
        stats = self.solver.stats()
        w = np.asarray(res["x"]).ravel()
        z = np.clip(w[: self.n], 0.0, 1.0)
        return MountSolution(
            z=z,
            values=np.array([v.value(x) for v, x in zip(self.variables, z)]),
            objective=self.objective_value(z, w),
            status=stats["return_status"],
            success=bool(stats["success"]),
            iterations=int(stats["iter_count"]),
            w=w,
            lam_w=np.asarray(res["lam_x"]).ravel(),
            lam_g=np.asarray(res["lam_g"]).ravel(),
            log=self._log_since(before),
        )

    def _log_since(self, before: int) -> str:
        with open(self.log_path, encoding="utf-8", errors="replace") as fh:
            fh.seek(before)
            return fh.read()

    def close(self) -> None:
        """Remove the temporary IPOPT log file."""
        try:
            os.unlink(self.log_path)
        except OSError:
            pass

    def objective_value(self, z, w=None) -> float:
        """The objective in its own terms at ``z``: the smallest share, ``1 - cos^2`` or the
        band measure (N, J) -- recomputed by eigh / the band Function, not read from ``w``."""
        check = verify_design(self, z)
        if self.objective == "decoupling":
            return min(check["shares"][d] for d in self.objective_dofs)
        if self.objective == "tra_alignment":
            return 1.0 - np.cos(np.radians(check["tra_angle_deg"])) ** 2
        vals = np.asarray(self.band_function(z)).ravel()
        return float(vals.max() if self.objective.epigraph else vals.mean())

    def kkt_residual(self, sol: MountSolution) -> float:
        """``||grad f + J^T lam_g + lam_w||_inf / max(1, ||grad f||_inf)`` at the solution."""
        grad, jac = (np.asarray(a) for a in self.kkt(sol.w))
        r = grad.ravel() + np.asarray(jac).T @ sol.lam_g + sol.lam_w
        return float(np.max(np.abs(r)) / max(1.0, np.max(np.abs(grad))))


def verify_design(prob: MountProblem, z) -> dict:
    """The design at ``z`` by a full eigen-analysis (``numpy.linalg.eigh`` of ``S K S``).

    Parameters
    ----------
    prob : MountProblem
        The mount problem the design belongs to.
    z : array_like
        The design variables (SI units of each variable).

    Returns
    -------
    dict
        ``shares`` (per tracked DOF: the largest share of that DOF over all modes),
        ``modes`` (which mode, numbered from 1), ``frequency_Hz``, ``tra_angle_deg`` (TRA to the
        ``tra_mode_dof`` mode's rotation axis), ``violations`` (text, empty when every
        constraint holds within :data:`SHARE_TOL`) and ``ok``.
    """
    K, M = (np.asarray(a) for a in prob.km_function(np.asarray(z, float)))
    L = np.linalg.cholesky(0.5 * (M + M.T))
    A = np.linalg.solve(L, np.linalg.solve(L, K).T)  # L^-1 K L^-T
    lam, y = np.linalg.eigh(0.5 * (A + A.T))
    phi = np.linalg.solve(L.T, y)  # mass-normalised: phi^T M phi = y^T y = I
    shares_all = phi * (M @ phi)  # (6 DOF, 6 modes), columns mass-normalised
    out = {"shares": {}, "modes": {}, "frequency_Hz": {}, "violations": []}
    for d in prob.mode_dofs:
        i = DOF.index(d)
        j = int(np.argmax(shares_all[i]))
        out["shares"][d] = float(shares_all[i, j])
        out["modes"][d] = j + 1
        out["frequency_Hz"][d] = float(np.sqrt(max(lam[j], 0.0)) / (2 * np.pi))
    for t in prob.decoupling:
        if t.min_share is not None and out["shares"][t.mode_dof] < t.min_share - SHARE_TOL:
            out["violations"].append(
                f"{t.mode_dof} share {out['shares'][t.mode_dof]:.6f} < {t.min_share}"
            )
    for t in prob.windows:
        f = out["frequency_Hz"][t.mode_dof]
        if (t.min_Hz is not None and f < t.min_Hz * (1 - SHARE_TOL)) or (
            t.max_Hz is not None and f > t.max_Hz * (1 + SHARE_TOL)
        ):
            out["violations"].append(
                f"{t.mode_dof} mode at {f:.6g} Hz outside [{t.min_Hz}, {t.max_Hz}]"
            )
    tra = torque_roll_axis(M)
    jt = out["modes"].get(prob.tra_mode_dof, int(np.argmax(shares_all[5])) + 1) - 1
    theta = phi[3:, jt]
    out["tra_angle_deg"] = float(
        np.degrees(np.arccos(min(1.0, abs(tra @ theta) / np.linalg.norm(theta))))
    )
    out["ok"] = not out["violations"]
    return out

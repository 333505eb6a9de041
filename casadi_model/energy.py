"""The named energy conventions and the force transmitted to the housing, in CasADi SX.

All amplitudes are zero-peak. With ``X_h`` the amplitude of harmonic ``h`` (coefficient of
``cos(h Omega t)``) and ``x_s = K^-1 F_g`` the static sag:

``paper`` (FINDINGS.md section 5: reproduces the published KE, PE within 0.3 %)
    ``x = x_s + X_1`` (static sag plus the first-harmonic amplitude, added in phase, first
    harmonic only whatever ``harmonics`` says), ``KE = Omega^2/2 x^T M x``,
    ``PE = 1/2 x^T K x``. Physically this "kinetic energy" is mostly the Omega^2-weighted static
    sag: it is not an energy of motion.
``cycle_mean``
    Time averages over one cycle of the dynamic response only (sag excluded), summed over
    harmonics: ``KE = sum_h (h Omega)^2/4 X_h^T M X_h``, ``PE = sum_h 1/4 X_h^T K X_h``.
``transmitted``
    Force and moment the springs transmit to the housing (about the CoM), per harmonic the
    amplitude ``K X_h``; ``force_N`` and ``moment_Nm`` are the Euclidean norms of its force and
    moment parts, summed over harmonics (an upper bound of the peak).

Examples
--------
>>> from pathlib import Path
>>> from casadi_model.loader import load_pump
>>> pump = load_pump(Path(__file__).parents[1] / "studies" / "pumps" / "baseline.yaml")
>>> e = energies(pump)
>>> abs(e["paper_kinetic_J"] / 1.051 - 1) < 0.003, abs(e["paper_potential_J"] / 0.0496 - 1) < 0.003
(True, True)
"""

from __future__ import annotations

import functools

import casadi as ca
import numpy as np

from .assembly import ModelKey, PumpModel, model_for, parameter_vector

ENERGY_OUTPUTS = (
    "paper_kinetic_J",
    "paper_potential_J",
    "paper_total_J",
    "cycle_mean_kinetic_J",
    "cycle_mean_potential_J",
    "cycle_mean_total_J",
    "transmitted_force_N",
    "transmitted_moment_Nm",
)
CONVENTIONS = ("paper", "cycle_mean")


def paper_energy_expr(model: PumpModel):
    """``(KE, PE)`` of the ``paper`` convention as SX expressions of ``model.p``.

    Parameters
    ----------
    model : PumpModel
        The symbolic model (:func:`casadi_model.assembly.model_for`).

    Returns
    -------
    KE, PE : casadi.SX
        Kinetic and potential energy (J).
    """
    x = model.x_static + model.X_1
    ke = model.speed**2 / 2 * ca.dot(x, model.M @ x)
    pe = 0.5 * ca.dot(x, model.K @ x)
    return ke, pe


def cycle_mean_energy_expr(model: PumpModel):
    """``(KE, PE)`` of the ``cycle_mean`` convention as SX expressions of ``model.p`` (with
    the imaginary parts of a complex model's amplitudes: phased loads, spring damping).

    Parameters
    ----------
    model : PumpModel
        The symbolic model.

    Returns
    -------
    KE, PE : casadi.SX
        Cycle-mean kinetic and elastic energy (J), summed over harmonics.
    """
    ke = 0
    pe = 0
    for j, h in enumerate(model.harmonics):
        X = model.X_h[:, j]
        ke += (h * model.speed) ** 2 / 4 * ca.dot(X, model.M @ X)
        pe += 0.25 * ca.dot(X, model.K @ X)
        if model.is_complex:
            Xi = model.X_h_im[:, j]
            ke += (h * model.speed) ** 2 / 4 * ca.dot(Xi, model.M @ Xi)
            pe += 0.25 * ca.dot(Xi, model.K @ Xi)
    return ke, pe


def transmitted_expr(model: PumpModel):
    """``(T, force, moment)``: T = K X_h (6 x H; its real part ``K X_re - B_h X_im`` for a
    complex model, whose force is ``(K + i B_h) X_h``: springs and their dampers) and the summed
    force and moment norms.

    Parameters
    ----------
    model : PumpModel
        The symbolic model.

    Returns
    -------
    T : casadi.SX
        The transmitted force and moment per harmonic (6 x H; N, N m).
    force, moment : casadi.SX
        Euclidean norms of its force and moment parts summed over harmonics (N, N m).
    """
    if not model.is_complex:
        T = model.K @ model.X_h
        force = 0
        moment = 0
        for j in range(len(model.harmonics)):
            force += ca.norm_2(T[0:3, j])
            moment += ca.norm_2(T[3:6, j])
        return T, force, moment
    force = moment = 0
    t_res = []
    for j, B in enumerate(model.B_h):
        xr, xi = model.X_h[:, j], model.X_h_im[:, j]
        tr, ti = model.K @ xr - B @ xi, model.K @ xi + B @ xr
        force += ca.norm_2(ca.vertcat(tr[0:3], ti[0:3]))
        moment += ca.norm_2(ca.vertcat(tr[3:6], ti[3:6]))
        t_res.append(tr)
    return ca.horzcat(*t_res), force, moment


@functools.lru_cache(maxsize=64)
def energy_function(key: ModelKey) -> ca.Function:
    """``p -> (paper KE, PE, total, cycle-mean KE, PE, total, force, moment)`` as one Function
    of the model of ``key`` (:func:`~casadi_model.assembly.model_key`: its inclined springs,
    loads and spring damping).

    Parameters
    ----------
    key : ModelKey
        The model's key.

    Returns
    -------
    casadi.Function
        Outputs named as :data:`ENERGY_OUTPUTS`; cached per key.
    """
    model = model_for(key)
    pk, pp = paper_energy_expr(model)
    ck, cp = cycle_mean_energy_expr(model)
    _, force, moment = transmitted_expr(model)
    outs = [pk, pp, pk + pp, ck, cp, ck + cp, force, moment]
    return ca.Function("energies", [model.p], outs, ["p"], list(ENERGY_OUTPUTS))


def energies(pump, harmonics=None) -> dict[str, float]:
    """All energy measures of a pump at its running speed (J, N, N m).

    Parameters
    ----------
    pump : Pump
    harmonics : sequence of int, optional
        Override of the pump's ``excitation.harmonics`` (the ``paper`` convention always uses
        the first harmonic only).

    Returns
    -------
    dict of str to float
        One entry per name of :data:`ENERGY_OUTPUTS`.
    """
    f = energy_function(model_for(pump, harmonics).key)
    values = f(parameter_vector(pump))
    return {name: float(np.asarray(v).item()) for name, v in zip(ENERGY_OUTPUTS, values)}


# ------------------------------------------------------------- damped (complex) amplitudes


def complex_energy_exprs(model: PumpModel, C, X_re, X_im, X1_re):
    """The :data:`ENERGY_OUTPUTS` for complex amplitudes ``X = X_re + i X_im`` (SX).

    Used with modal damping (``C`` the 6x6 damping matrix); with ``C = 0`` and ``X_im = 0``
    every output equals :func:`energy_function`'s. All amplitudes are zero-peak, ``X_h`` the
    complex amplitude of harmonic ``h`` (``x(t) = Re(X_h exp(i h Omega t))``).

    * ``paper``: ``x = x_s + Re X_1``, the displacement at top dead centre (t = 0) of the
      first harmonic, which is ``x_s + X_1`` when undamped; then as :func:`paper_energy_expr`.
    * ``cycle_mean``: ``KE = sum_h (h Omega)^2/4 (X_re^T M X_re + X_im^T M X_im)``,
      ``PE = sum_h 1/4 (X_re^T K X_re + X_im^T K X_im)``.
    * transmitted: per harmonic ``T_h = (K + i h Omega C) X_h`` (springs and dampers), force and
      moment amplitudes ``sqrt(|Re T|^2 + |Im T|^2)`` of the force and moment parts, summed
      over harmonics.

    Parameters
    ----------
    model : PumpModel
    C : casadi.SX
        6x6 damping matrix (N s/m ...), a symbol or an expression.
    X_re, X_im : casadi.SX
        6 x H real and imaginary parts of the amplitudes of ``model.harmonics``.
    X1_re : casadi.SX
        Real part of the first-harmonic amplitude (6).

    Returns
    -------
    list of casadi.SX
        In the order of :data:`ENERGY_OUTPUTS`.
    """
    w = model.speed
    M, K = model.M, model.K
    x = model.x_static + X1_re
    pk = w**2 / 2 * ca.dot(x, M @ x)
    pp = 0.5 * ca.dot(x, K @ x)
    ck = 0
    cp = 0
    force = 0
    moment = 0
    for j, h in enumerate(model.harmonics):
        xr, xi = X_re[:, j], X_im[:, j]
        ck += (h * w) ** 2 / 4 * (ca.dot(xr, M @ xr) + ca.dot(xi, M @ xi))
        cp += 0.25 * (ca.dot(xr, K @ xr) + ca.dot(xi, K @ xi))
        t_re = K @ xr - h * w * (C @ xi)
        t_im = K @ xi + h * w * (C @ xr)
        force += ca.norm_2(ca.vertcat(t_re[0:3], t_im[0:3]))
        moment += ca.norm_2(ca.vertcat(t_re[3:6], t_im[3:6]))
    return [pk, pp, pk + pp, ck, cp, ck + cp, force, moment]

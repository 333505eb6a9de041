"""Assembly of the model: the parameter vector ``p``, M (Eq. 7), K(p) (Eq. 8) and forces.

The parameter vector ``p`` is the one interface between a pump and the mathematics. It holds,
in this order (SI units):

=====================================  ==========================================
``mass.m``, ``mass.Ixx`` ... ``mass.Iyz``  mass (kg) and inertia tensor (kg m^2)
``gravity``                              m/s^2
``excitation.speed``                     crank speed Omega (rad/s)
``excitation.reciprocating_mass``        m_r (kg)
``excitation.crank_radius``              R (m)
``excitation.rod_length``                L (m)
``excitation.cylinder_offset``           b (m)
``<spring>.kxx`` ... ``<spring>.rz``     nine entries per spring, in file order
=====================================  ==========================================

:class:`PumpModel` builds every quantity once, as CasADi SX expressions of ``p``, and wraps them
in ``casadi.Function`` objects; numeric values always come from evaluating those Functions.
Optimisation and calibration only choose which entries of ``p`` are free.

Examples
--------
>>> from casadi_model.loader import load_pump
>>> from pathlib import Path
>>> pump = load_pump(Path(__file__).parents[1] / "studies" / "pumps" / "baseline.yaml")
>>> K = stiffness_matrix_numeric(pump)
>>> round(K[0, 0]), round(K[2, 2])
(97690, 37450)
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .pump import INERTIA_KEYS, MassProperties, Pump, SPRING_PARAMETERS
from .crank import harmonic_force_amplitudes, shaking_force_direction
from .springs import spring_stiffness_block

DOF = ("x", "y", "z", "thx", "thy", "thz")
DOF_UNITS = ("m", "m", "m", "rad", "rad", "rad")
HEAD_PARAMETERS = (
    "mass.m", *(f"mass.{k}" for k in INERTIA_KEYS), "gravity", "excitation.speed",
    "excitation.reciprocating_mass", "excitation.crank_radius", "excitation.rod_length",
    "excitation.cylinder_offset",
)
N_HEAD = len(HEAD_PARAMETERS)


@dataclass(frozen=True)
class ParameterLayout:
    """Names of the entries of ``p`` for a pump with the given spring names."""

    spring_names: tuple[str, ...]

    @property
    def names(self) -> tuple[str, ...]:
        return HEAD_PARAMETERS + tuple(
            f"{s}.{k}" for s in self.spring_names for k in SPRING_PARAMETERS)

    @property
    def size(self) -> int:
        return N_HEAD + 9 * len(self.spring_names)

    def index(self, name: str) -> int:
        """Index of a named entry (``"spring1.kzz"``, ``"excitation.speed"``, ...)."""
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(name) from None

    def spring_index(self, spring: int, parameter: str) -> int:
        """Index of ``parameter`` (``kxx``..``rz``) of the spring at position ``spring``."""
        return N_HEAD + 9 * spring + SPRING_PARAMETERS.index(parameter)


def parameter_layout(pump: Pump) -> ParameterLayout:
    """The :class:`ParameterLayout` of a pump."""
    return ParameterLayout(tuple(s.name for s in pump.springs))


def parameter_vector(pump: Pump) -> np.ndarray:
    """The numeric parameter vector ``p`` of a pump (see module docstring)."""
    e = pump.excitation
    head = [*pump.mass.as_tuple(), pump.gravity, e.speed, e.reciprocating_mass,
            e.crank_radius, e.rod_length, e.cylinder_offset]
    springs = [v for s in pump.springs for v in s.parameters()]
    return np.asarray(head + springs, dtype=float)


def mass_matrix_expr(mass):
    """Eq. 7 from ``(m, Ixx, Iyy, Izz, Ixy, Ixz, Iyz)`` (SX or numbers): products of inertia
    enter with a minus sign off the diagonal (``M[3, 5] = -Ixz``)."""
    m, ixx, iyy, izz, ixy, ixz, iyz = (mass[i] for i in range(7))
    rot = ca.vertcat(
        ca.horzcat(ixx, -ixy, -ixz),
        ca.horzcat(-ixy, iyy, -iyz),
        ca.horzcat(-ixz, -iyz, izz),
    )
    return ca.diagcat(m * ca.SX.eye(3), rot)


def mass_matrix_numeric(mass: MassProperties) -> np.ndarray:
    """Eq. 7 as a numpy array (evaluated from :func:`mass_matrix_expr`).

    >>> float(mass_matrix_numeric(MassProperties(6.159, 0.010618, 0.025819, 0.02388, 0, 0.005343, 0))[3, 5])
    -0.005343
    """
    return np.asarray(ca.evalf(mass_matrix_expr(ca.DM(mass.as_tuple()))))


class PumpModel:
    """The symbolic model of a pump with ``n_springs`` springs and the given harmonics.

    Attributes (all CasADi SX expressions of the symbol ``p``)
    ----------------------------------------------------------
    p : the parameter vector (see :class:`ParameterLayout`)
    M, K : 6x6 mass (Eq. 7) and stiffness (Eq. 8 summed over springs) matrices
    F_g : gravity force ``[0, 0, -m g, 0, 0, 0]`` (N)
    F_h : 6 x H matrix, column j the force of harmonic ``harmonics[j]`` (zero-peak, N / N m)
    x_static : static sag ``K^-1 F_g`` (m, rad)
    X_h : 6 x H steady-state amplitudes ``(K - (h Omega)^2 M)^-1 F_h``: signed coefficients of
        ``cos(h Omega t)`` (zero-peak), crank at TDC at t = 0.
    F_1, X_1 : the first-harmonic force and amplitude, always built (the paper's energy uses
        the first harmonic whatever ``harmonics`` says); ``X_h`` reuses them when 1 is listed.

    Use :func:`pump_model` to get a cached instance.
    """

    def __init__(self, n_springs: int, harmonics: tuple[int, ...] = (1,)):
        self.n_springs = n_springs
        self.harmonics = tuple(harmonics)
        p = ca.SX.sym("p", N_HEAD + 9 * n_springs)
        self.p = p
        m, g, speed = p[0], p[7], p[8]
        m_r, radius, rod, offset = p[9], p[10], p[11], p[12]
        self.speed = speed
        self.M = mass_matrix_expr(p[0:7])
        K = ca.SX.zeros(6, 6)
        for i in range(n_springs):
            K += spring_stiffness_block(p[N_HEAD + 9 * i: N_HEAD + 9 * (i + 1)])
        self.K = K
        self.F_g = ca.vertcat(0, 0, -m * g, 0, 0, 0)
        amplitudes = harmonic_force_amplitudes(m_r, radius, rod, speed)
        direction = shaking_force_direction(offset)
        self.F_h = ca.horzcat(*[amplitudes[h - 1] * direction for h in self.harmonics])
        self.x_static = ca.solve(K, self.F_g)
        self.F_1 = amplitudes[0] * direction
        self.X_1 = ca.solve(K - speed**2 * self.M, self.F_1)
        self.X_h = ca.horzcat(*[
            self.X_1 if h == 1 else ca.solve(K - (h * speed) ** 2 * self.M, self.F_h[:, j])
            for j, h in enumerate(self.harmonics)
        ])
        self.functions = {
            "mass_matrix": ca.Function("mass_matrix", [p], [self.M], ["p"], ["M"]),
            "stiffness_matrix": ca.Function("stiffness_matrix", [p], [K], ["p"], ["K"]),
            "gravity_force": ca.Function("gravity_force", [p], [self.F_g], ["p"], ["F_g"]),
            "harmonic_force": ca.Function("harmonic_force", [p], [self.F_h], ["p"], ["F_h"]),
            "static_displacement": ca.Function("static_displacement", [p], [self.x_static],
                                               ["p"], ["x_static"]),
            "harmonic_amplitudes": ca.Function("harmonic_amplitudes", [p], [self.X_h],
                                               ["p"], ["X_h"]),
        }

    def function(self, name: str) -> ca.Function:
        """One of the model's CasADi Functions by name."""
        return self.functions[name]

    def evaluate(self, name: str, p) -> np.ndarray:
        """Evaluate a named Function at a numeric parameter vector."""
        return np.asarray(self.functions[name](np.asarray(p, dtype=float)))


@functools.lru_cache(maxsize=64)
def pump_model(n_springs: int, harmonics: tuple[int, ...] = (1,)) -> PumpModel:
    """A cached :class:`PumpModel` (building one takes milliseconds; reuse is free)."""
    return PumpModel(n_springs, tuple(harmonics))


def model_for(pump: Pump, harmonics=None) -> PumpModel:
    """The cached model for a pump (its own harmonics unless ``harmonics`` is given)."""
    return pump_model(len(pump.springs), tuple(harmonics or pump.excitation.harmonics))


def stiffness_matrix_numeric(pump: Pump) -> np.ndarray:
    """K of a pump, evaluated from the model's ``stiffness_matrix`` Function."""
    return model_for(pump).evaluate("stiffness_matrix", parameter_vector(pump))


def mass_matrix_of(pump: Pump) -> np.ndarray:
    """M of a pump, evaluated from the model's ``mass_matrix`` Function."""
    return model_for(pump).evaluate("mass_matrix", parameter_vector(pump))


def gravity_force_numeric(pump: Pump) -> np.ndarray:
    """F_g of a pump (N), from the model's ``gravity_force`` Function."""
    return model_for(pump).evaluate("gravity_force", parameter_vector(pump)).ravel()

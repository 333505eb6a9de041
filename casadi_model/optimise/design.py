"""The design map: which entries of the parameter vector ``p`` the optimiser chooses.

A :class:`Variable` sets one spring parameter (``kxx .. rz``) of every spring of a ``target``.
The NLP works in scaled variables ``z`` in [0, 1]: ``value = lower + z (upper - lower)``. A
rigidity variable may carry ``tie``: other rigidities of the same springs set to
``factor x value`` (a helical spring's ``Kxx = Kyy = (E/G) Kzz``). The map is
``p = keep * p_pump + S (lower + z span)`` (:func:`design_map`); a tie is one more row of the
selection matrix ``S`` holding the factor.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..assembly import parameter_layout
from ..pump import RIGIDITY_KEYS, Pump


@dataclass(frozen=True)
class Variable:
    """One design variable: ``parameter`` of every spring of ``target`` in ``[lower, upper]``.

    Parameters
    ----------
    target : str
        A spring name or group of the pump.
    parameter : str
        ``kxx .. ktz`` or ``rx, ry, rz``.
    lower, upper : float
        Bounds (SI).
    tie : tuple
        ``((parameter, factor), ...)``, rigidities of the same springs set to
        ``factor x value`` (only for a rigidity variable; factors > 0).

    Examples
    --------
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
                raise ValueError(
                    f"tie {par!r}: a rigidity key other than {self.parameter!r}, each at most once"
                )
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


def selection_matrix(pump: Pump, variables) -> np.ndarray:
    """(n_p, n_var) matrix: column j holds 1 at the entries of ``p`` variable j sets and the
    tie factor at the entries it ties (``p_entry = factor x value``).

    Raises ValueError when two variables (or a variable and a tie) set the same entry.

    Parameters
    ----------
    pump : Pump
        The pump (its parameter layout).
    variables : sequence of Variable
        The design variables.

    Returns
    -------
    numpy.ndarray
        (n_p, n_var).

    Examples
    --------
    >>> from pathlib import Path
    >>> from casadi_model.loader import load_pump
    >>> pump = load_pump(Path(__file__).parents[2] / "studies" / "pumps" / "baseline.yaml")
    >>> S = selection_matrix(pump, [Variable("suspension", "kzz", 3700, 18700)])
    >>> S.shape[1], int(S.sum())
    (1, 4)
    """
    layout = parameter_layout(pump)
    S = np.zeros((layout.size, len(variables)))
    for j, v in enumerate(variables):
        for i in pump.select(v.target):
            for par, factor in ((v.parameter, 1.0),) + tuple(v.tie):
                k = layout.spring_index(i, par)
                if np.any(S[k] != 0):
                    raise ValueError(f"two variables set {par} of spring {i + 1} ({v.name})")
                S[k, j] = float(factor)
    return S


def design_map(S: np.ndarray, variables, z, P):
    """``p = keep * P + S (lower + z span)``: the full parameter vector from scaled ``z``.

    ``keep`` is 0 at every entry a variable (or its tie) sets, 1 elsewhere.

    Parameters
    ----------
    S : numpy.ndarray
        :func:`selection_matrix` (n_p, n_var).
    variables : sequence of Variable
        The design variables (their bounds).
    z : casadi.MX or numpy.ndarray
        Scaled variables in [0, 1].
    P : casadi.MX or numpy.ndarray
        The pump's parameter vector (the entries no variable sets).

    Returns
    -------
    casadi.MX or numpy.ndarray
        The full parameter vector p.

    Examples
    --------
    >>> import numpy as np
    >>> S = np.array([[1.0], [0.0], [2.0]])
    >>> p = design_map(S, [Variable("a", "kzz", 10.0, 20.0)], ca.DM(0.5), ca.DM([1.0, 7.0, 1.0]))
    >>> np.asarray(p).ravel().tolist()
    [15.0, 7.0, 30.0]
    """
    keep = 1.0 - np.any(S != 0, axis=1)
    lo = np.array([v.lower for v in variables])
    span = np.array([v.upper - v.lower for v in variables])
    return keep * P + ca.mtimes(ca.DM(S), lo + z * span)


def pump_values(pump: Pump, variables, p0) -> np.ndarray:
    """The pump's own value of each variable (first spring of its target) in ``p0``.

    Parameters
    ----------
    pump : Pump
        The pump.
    variables : sequence of Variable
        The design variables.
    p0 : numpy.ndarray
        The pump's parameter vector.

    Returns
    -------
    numpy.ndarray
        One value per variable (SI).
    """
    layout = parameter_layout(pump)
    return np.array(
        [p0[layout.spring_index(pump.select(v.target)[0], v.parameter)] for v in variables]
    )

"""Gas torque from a cylinder-pressure curve, and the share of it the pump body feels.

The cylinder pressure ``p(theta)`` (absolute, Pa) pushes on the piston and on the cylinder head:
the two forces are internal to the pump, but the crank takes the torque

``T_g(theta) = -(p(theta) - p_shell) A dx_p/dtheta``      (N m)

with ``A = pi d^2 / 4`` the bore area and ``x_p(theta)`` the piston's distance from top dead
centre along the cylinder axis: the slider-crank kinematics of :mod:`casadi_model.crank`
(exact, Eq. 1, with the pump's ``crank_radius`` and ``rod_length``; ``dx_p/dtheta`` is the
CasADi derivative of that one formula, :func:`casadi_model.crank.piston_slope`). ``T_g`` is the load torque the compression puts on the
shaft (positive opposing the rotation): its mean over a revolution is the indicated work per
radian, ``mean(T_g) = -(1/2 pi) closed-integral p dV`` (the ``p_shell`` term integrates to zero
over a cycle), so ``mean(T_g) Omega`` is the indicated power.

The motor supplies its torque ``T_m`` to the rotor and the pump body (stator, cylinder,
bearings) reacts both: it feels the pure moment ``T_g - T_m`` about the shaft axis (pump z; the
crank is taken to turn in the positive sense about +z, so a load torque on the shaft is a
moment +T_g on the body). Per harmonic ``h`` of the crank speed:

* ``constant_torque`` motor (rotor inertia large, or torque independent of speed within a
  cycle): ``T_m = mean(T_g)``, the body feels the whole fluctuation, factor 1;
* ``induction`` motor with rotor (plus crankshaft) inertia ``J_r`` and torque-speed slope
  ``c`` (``T_m = T_0 - c (omega - Omega)``): the speed ripple is
  ``delta omega_h = -T_h / (i h Omega J_r + c)``, so harmonic ``h`` reaches the body with the
  factor ``i h Omega J_r / (i h Omega J_r + c)`` (the rest is absorbed by the motor).

The curve (``crank_angle_deg, pressure_Pa``; 0 deg at TDC, angles increasing with the rotation,
any spacing within one revolution) is resampled periodically (linear interpolation, with the
first point repeated one revolution on) onto ``N`` equally spaced angles ``theta_k = 2 pi k /
N``, ``N`` the number of points of the curve. The harmonics are the discrete Fourier
coefficients of ``T_g(theta_k)``: ``T_g(theta) ~ mean + Re(sum_h T_h exp(i h theta))`` with
``T_h = (2/N) sum_k T_g(theta_k) exp(-i h theta_k)`` (zero-peak amplitude ``|T_h|``, phase
``arg T_h``), the convention of :mod:`casadi_model.loads` with ``theta = Omega t``. The body
moment's harmonics ``factor_h T_h`` enter the pump's ``excitation.loads`` as moments about z,
so every study kind takes them through :func:`casadi_model.assembly.model_for`.

They are those of the operating point: the curve is one speed's, and the induction split is
evaluated at the pump's ``excitation.speed``; a sweep or a transient holds the moment
harmonics fixed while the speed changes (the inertial force scales with ``Omega^2``).

Examples
--------
>>> import numpy as np
>>> theta = np.linspace(0.0, 360.0, 360, endpoint=False)
>>> p = 1e5 + 5e5 * np.exp(-(((theta - 20.0) / 40.0) ** 2))  # a pressure bump after TDC
>>> g = gas_torque(theta, p, 0.022, 1e5, 0.0054774, 0.0219096, harmonics=3)
>>> g.mean_Nm < 0  # after TDC the gas drives the crank (an expansion): a negative load torque
True
>>> len(g.moment_Nm), bool(np.all(g.factor == 1))
(3, True)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .crank import piston_slope
from .pump import HarmonicLoad

MOTOR_MODELS = ("constant_torque", "induction")


class TooFewSamples(ValueError):
    """More harmonics asked for than the curve's samples resolve."""


@dataclass(frozen=True)
class GasTorque:
    """The gas torque of one pressure curve and the body moment it leaves (SI units).

    Attributes
    ----------
    theta_rad, pressure_Pa, torque_Nm : numpy.ndarray
        The resampled curve: ``N`` equally spaced crank angles from TDC, the cylinder pressure
        and the crank's load torque ``T_g`` there.
    mean_Nm : float
        ``mean(T_g)``: the indicated work per radian (N m).
    harmonics : tuple of int
        ``1 .. H``.
    crank_complex : numpy.ndarray
        ``T_h``, complex zero-peak amplitudes of ``T_g`` (N m).
    factor : numpy.ndarray
        The motor split: the share ``factor_h`` of ``T_h`` the body feels (complex).
    moment_Nm, phase_rad : numpy.ndarray
        ``|factor_h T_h|`` and ``arg(factor_h T_h)``: the body moment about z per harmonic.
    """

    theta_rad: np.ndarray
    pressure_Pa: np.ndarray
    torque_Nm: np.ndarray
    mean_Nm: float
    harmonics: tuple[int, ...]
    crank_complex: np.ndarray
    factor: np.ndarray
    moment_Nm: np.ndarray
    phase_rad: np.ndarray
    speed: float = 0.0

    def body_moment(self, theta) -> np.ndarray:
        """The body moment about z rebuilt from the harmonics kept, ``Re(sum_h M_h e^{i h theta})``
        (N m), at crank angles ``theta`` (rad)."""
        theta = np.asarray(theta, dtype=float)
        amp = self.moment_Nm * np.exp(1j * self.phase_rad)
        return np.real(np.exp(1j * np.outer(theta, self.harmonics)) @ amp)

    def truncation_Nm(self) -> float:
        """Largest difference between the crank torque's fluctuation ``T_g - mean`` and its
        harmonics kept (constant-torque motor: what the body moment leaves out), N m."""
        kept = np.real(np.exp(1j * np.outer(self.theta_rad, self.harmonics)) @ self.crank_complex)
        return float(np.max(np.abs(self.torque_Nm - self.mean_Nm - kept)))

    def summary(self) -> dict:
        """The ``gas_torque`` summary key: ``{mean_Nm, harmonics, moment_Nm, phase_rad, ...}``."""
        return {
            "mean_Nm": self.mean_Nm,
            "harmonics": list(self.harmonics),
            "moment_Nm": self.moment_Nm.tolist(),
            "phase_rad": self.phase_rad.tolist(),
            "crank_torque_Nm": np.abs(self.crank_complex).tolist(),
            "motor_factor": np.abs(self.factor).tolist(),
            "peak_to_peak_Nm": float(np.ptp(self.torque_Nm)),
            "truncation_max_Nm": self.truncation_Nm(),
            "speed_rad_s": self.speed,
            "indicated_power_W": self.mean_Nm * self.speed,
            "samples": int(self.theta_rad.size),
        }


def resample_periodic(angle_deg, pressure_Pa, n: int | None = None):
    """The curve on ``n`` equally spaced angles of one revolution (periodic linear interpolation).

    Parameters
    ----------
    angle_deg : array_like
        Strictly increasing crank angles (deg) within one revolution: ``0 <= a < 360``.
    pressure_Pa : array_like
        Cylinder pressure at those angles (Pa).
    n : int, optional
        Number of samples (default: as many as the curve has).

    Returns
    -------
    theta_rad, pressure_Pa : numpy.ndarray

    Examples
    --------
    >>> th, p = resample_periodic([0.0, 180.0], [1.0, 3.0], 4)
    >>> p.tolist()  # at 0, 90, 180, 270 deg
    [1.0, 2.0, 3.0, 2.0]
    """
    a = np.asarray(angle_deg, dtype=float)
    p = np.asarray(pressure_Pa, dtype=float)
    n = a.size if n is None else int(n)
    theta = 2 * np.pi * np.arange(n) / n
    resampled = np.interp(np.degrees(theta), a, p, period=360.0)
    return theta, resampled


def crank_torque(
    theta_rad, pressure_Pa, bore: float, shell_pressure: float, crank_radius, rod_length
):
    """``T_g = -(p - p_shell) A dx_p/dtheta`` (N m) at the given crank angles.

    Parameters
    ----------
    theta_rad : array_like
        Crank angles from TDC (rad).
    pressure_Pa : array_like
        Absolute cylinder pressure at those angles (Pa), same shape.
    bore : float
        Cylinder bore (m).
    shell_pressure : float
        Pressure on the piston's back, in the shell (Pa).
    crank_radius, rod_length : float
        Slider-crank geometry (m).

    Returns
    -------
    numpy.ndarray
        The gas torque on the crank (N m), shape of ``theta_rad``.

    Examples
    --------
    >>> crank_torque([0.0, np.pi], [9e5, 9e5], 0.022, 1e5, 0.005, 0.02).round(12).tolist()
    [-0.0, -0.0]
    """
    area = math.pi * bore**2 / 4
    slope = piston_slope(theta_rad, crank_radius, rod_length)
    return -(np.asarray(pressure_Pa, dtype=float) - shell_pressure) * area * slope


def fourier_coefficients(values, harmonics: int):
    """``(mean, c_1..c_H)`` of equally spaced samples of one period: ``v ~ mean + Re(sum c_h
    exp(i h theta))`` (zero-peak complex amplitudes, by the real FFT).

    Parameters
    ----------
    values : array_like, shape (n,)
        Equally spaced samples of one period (any unit).
    harmonics : int
        Number of harmonics ``H`` wanted; needs ``n > 2 H``.

    Returns
    -------
    mean : float
        The mean of the samples (their unit).
    coefficients : numpy.ndarray of complex, shape (H,)
        Zero-peak complex amplitudes ``c_1 .. c_H``.

    Raises
    ------
    TooFewSamples
        When ``harmonics >= n / 2``.

    Examples
    --------
    >>> th = 2 * np.pi * np.arange(8) / 8
    >>> m, c = fourier_coefficients(1 + 2 * np.cos(th - 0.5), 2)
    >>> round(m, 12), np.round(np.abs(c), 12).tolist(), round(float(np.angle(c[0])), 12)
    (1.0, [2.0, 0.0], -0.5)
    """
    v = np.asarray(values, dtype=float)
    if harmonics >= v.size / 2:
        raise TooFewSamples(
            f"expected fewer harmonics: {harmonics} need more than {2 * harmonics} samples "
            f"of the curve, it has {v.size}"
        )
    spectrum = np.fft.rfft(v)
    return float(spectrum[0].real / v.size), 2.0 * spectrum[1 : harmonics + 1] / v.size


def motor_factor(
    harmonics, speed: float, model: str = "constant_torque", rotor_inertia=0.0, torque_slope=0.0
):
    """The share of each torque harmonic the body feels (complex, see the module docstring).

    Parameters
    ----------
    harmonics : sequence of int
    speed : float
        Crank speed Omega (rad/s).
    model : {"constant_torque", "induction"}
    rotor_inertia : float
        ``J_r`` (kg m^2), induction only.
    torque_slope : float
        ``c`` (N m s/rad), induction only.

    Returns
    -------
    numpy.ndarray of complex, shape (len(harmonics),)
        Per harmonic the factor on the crank torque (ones for ``constant_torque``,
        ``i w J_r / (i w J_r + c)`` with ``w = h speed`` for ``induction``).

    Raises
    ------
    ValueError
        An unknown ``model``.

    Examples
    --------
    >>> f = motor_factor([1, 2], 100.0, "induction", rotor_inertia=0.01, torque_slope=1.0)
    >>> np.round(np.abs(f), 4).tolist()  # |i w J / (i w J + c)|, w = h Omega
    [0.7071, 0.8944]
    """
    h = np.asarray(harmonics, dtype=float)
    if model == "constant_torque":
        return np.ones(h.size, dtype=complex)
    if model != "induction":
        raise ValueError(f"motor model {model!r}: expected one of {', '.join(MOTOR_MODELS)}")
    inertial = 1j * h * speed * rotor_inertia
    return inertial / (inertial + torque_slope)


def gas_torque(
    angle_deg,
    pressure_Pa,
    bore: float,
    shell_pressure: float,
    crank_radius: float,
    rod_length: float,
    *,
    harmonics: int = 10,
    speed: float = 0.0,
    motor: dict | None = None,
) -> GasTorque:
    """The gas torque of a pressure curve, its harmonics and the body moment (module docstring).

    Parameters
    ----------
    angle_deg, pressure_Pa : array_like
        The curve: crank angle from TDC (deg, increasing, within one revolution) and absolute
        cylinder pressure (Pa).
    bore : float
        Cylinder bore (m).
    shell_pressure : float
        Pressure on the piston's back, in the shell (Pa).
    crank_radius, rod_length : float
        Slider-crank geometry (m).
    harmonics : int
        Number of harmonics kept (1 .. H).
    speed : float
        Crank speed (rad/s), for the induction split.
    motor : dict, optional
        ``{model, rotor_inertia, torque_slope}`` (default ``constant_torque``).

    Returns
    -------
    GasTorque
    """
    theta, p = resample_periodic(angle_deg, pressure_Pa)
    torque = crank_torque(theta, p, bore, shell_pressure, crank_radius, rod_length)
    mean, crank = fourier_coefficients(torque, harmonics)
    orders = tuple(range(1, harmonics + 1))
    factor = motor_factor(orders, speed, **(motor or {}))
    body = factor * crank
    return GasTorque(
        theta_rad=theta,
        pressure_Pa=p,
        torque_Nm=torque,
        mean_Nm=mean,
        harmonics=orders,
        crank_complex=crank,
        factor=factor,
        moment_Nm=np.abs(body),
        phase_rad=np.angle(body),
        speed=float(speed),
    )


def read_pressure_curve(path):
    """``(crank_angle_deg, pressure_Pa)`` from a CSV file with those two columns (header row).

    Parameters
    ----------
    path : str or os.PathLike
        A CSV file with the header ``crank_angle_deg,pressure_Pa`` (``#`` lines are comments).

    Returns
    -------
    angle_deg, pressure_Pa : numpy.ndarray
        Crank angle (deg) and absolute pressure (Pa), checked by :func:`check_pressure_curve`.

    Raises
    ------
    ValueError
        A missing column, a non-finite value, fewer than 8 points, angles not strictly
        increasing within ``[0, 360)`` deg, or a pressure <= 0 (the curve is absolute).
    """
    import csv

    with open(path, newline="", encoding="utf-8") as handle:
        rows = [r for r in csv.reader(line for line in handle if not line.startswith("#")) if r]
    if not rows or rows[0][:2] != ["crank_angle_deg", "pressure_Pa"]:
        raise ValueError("expected the header 'crank_angle_deg,pressure_Pa'")
    try:
        data = np.array([[float(r[0]), float(r[1])] for r in rows[1:]], dtype=float)
    except (ValueError, IndexError):
        raise ValueError("expected two numbers per row (crank_angle_deg, pressure_Pa)") from None
    return check_pressure_curve(data[:, 0] if data.size else [], data[:, 1] if data.size else [])


def check_pressure_curve(angle_deg, pressure_Pa):
    """The curve as two float arrays, refused (ValueError) unless usable (see
    :func:`read_pressure_curve`).

    Parameters
    ----------
    angle_deg : array_like
        Crank angles from TDC (deg), strictly increasing within ``[0, 360)``.
    pressure_Pa : array_like
        Absolute cylinder pressure (Pa), > 0, same length (at least 8 points).

    Returns
    -------
    angle_deg, pressure_Pa : numpy.ndarray
        The two curves as float arrays.

    Raises
    ------
    ValueError
        When the curve is unusable (the message says why).
    """
    a = np.asarray(angle_deg, dtype=float)
    p = np.asarray(pressure_Pa, dtype=float)
    if a.size < 8:
        raise ValueError(f"expected at least 8 points over one revolution, got {a.size}")
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(p))):
        raise ValueError("expected finite angles and pressures")
    if a[0] < 0 or a[-1] >= 360 or np.any(np.diff(a) <= 0):
        raise ValueError("expected crank angles strictly increasing within [0, 360) deg")
    if np.any(p <= 0):
        raise ValueError("expected absolute pressures > 0 Pa")
    return a, p


def gas_loads(torque: GasTorque):
    """The body moment as ``excitation.loads`` entries: one moment about z per harmonic.

    Parameters
    ----------
    torque : GasTorque
        The gas torque (:func:`gas_torque`).

    Returns
    -------
    tuple of casadi_model.pump.HarmonicLoad
    """
    return tuple(
        HarmonicLoad(
            harmonic=h,
            moment_Nm=(0.0, 0.0, float(m)),
            phase_rad=float(phi),
            origin="gas",
        )
        for h, m, phi in zip(torque.harmonics, torque.moment_Nm, torque.phase_rad)
    )


def harmonic_frame(torque: GasTorque):
    """The ``gas_torque`` table: one row per harmonic (crank torque, motor factor, body moment).

    Columns ``harmonic, crank_torque_Nm, crank_phase_rad, motor_factor_abs, motor_factor_phase_rad,
    moment_Nm, phase_rad``.

    Parameters
    ----------
    torque : GasTorque
        The gas torque (:func:`gas_torque`).

    Returns
    -------
    pandas.DataFrame
        One row per harmonic; torques in N m, phases in rad, the motor factor dimensionless.
    """
    import pandas as pd

    return pd.DataFrame(
        {
            "harmonic": list(torque.harmonics),
            "crank_torque_Nm": np.abs(torque.crank_complex),
            "crank_phase_rad": np.angle(torque.crank_complex),
            "motor_factor_abs": np.abs(torque.factor),
            "motor_factor_phase_rad": np.angle(torque.factor),
            "moment_Nm": torque.moment_Nm,
            "phase_rad": torque.phase_rad,
        }
    )

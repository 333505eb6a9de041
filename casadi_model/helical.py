"""Rigidities of a helical compression spring from its coil geometry, and its design checks.

Every function works on numbers and on CasADi SX alike (``ca.if_else`` where a branch is
needed), so a later design map can compute the ``kxx .. ktz`` entries of ``p`` from geometry
variables symbolically. Notation (SI): wire diameter ``d``, mean coil radius ``r`` (mean
diameter ``D = 2 r``), ``n`` active coils, installed (loaded) height ``l``, axial load ``P``
(compressive, N), Young's and shear moduli ``E``, ``G``, wire second moment
``I = pi d^4 / 64``.

Models of the six rigidities (own axes: z the coil axis)
--------------------------------------------------------
* axial, both models: ``kzz = G d^4 / (8 D^3 n) = G d^4 / (64 r^3 n)`` (Wahl, *Mechanical
  Springs*, 2nd ed. 1963; EN 13906-1:2013, the spring rate ``R``).
* ``model: paper`` (FINDINGS.md section 1, reproduces the paper with ``n = 1``):
  ``kxx = kyy = E d^4 / (64 r^3 n) = E I / (pi r^3 n)``; ``ktx, kty, ktz`` given.
* ``model: column``: the spring as an equivalent column of its installed height ``l``
  (Haringx, "On highly compressible helical springs and rubber rods, and their application
  for vibration-free mountings", Philips Res. Rep. 3-4, 1948-1949; Wahl, the chapter on
  buckling and lateral loading of compression springs):

  - shear rigidity of the column (force per shear strain) ``beta = E I l / (pi n r^3)``,
  - bending rigidity (moment per curvature)
    ``alpha = 2 E G I l / (pi n r (E + 2 G))`` (a coil under a bending moment ``M``: the
    wire carries ``M cos phi`` in bending and ``M sin phi`` in torsion, ``J = 2 I``),
  - both computed at the installed height (Haringx scales the free-height rigidities by
    ``l / l0``, which is the same thing).
  - lateral rigidity with the axial load's effect (Haringx's column: ``alpha psi' = M``,
    ``y' - psi = (Q + P psi) / beta``; solved here), with ``u^2 = P (1 + P/beta) / alpha``:

    * ``end: fixed`` (both ends clamped and held parallel):
      ``1 / kxx = (1/P) [2 (1 + P/beta) tan(u l / 2) / u - l]``
      ``-> l / beta + l^3 / (12 alpha)`` as ``P -> 0``;
    * ``end: hinged`` (clamped at its seat, the pump end free to turn):
      ``1 / kxx = (1/P) [(1 + P/beta) tan(u l) / u - l]`` ``-> l / beta + l^3 / (3 alpha)``.

    A short spring tends to pure shear, ``kxx -> beta / l``, which is the paper's rule
    ``E I / (pi n r^3)``; a tall one to bending, ``kxx -> 12 alpha / l^3`` (fixed ends).
  - tilt (bending) rigidity ``ktx = kty = alpha / l`` for fixed ends: exact for ``P = 0`` about
    the column's elastic centre, its mid-height (there the fixed-end column's lateral and tilt
    stiffnesses decouple), so a column-model spring's ``position`` is best its mid-height;
    ``0`` for a hinged pump end (a hinge carries no moment). The axial load's effect on tilt is
    left out, as the model has no geometric stiffness.
  - torsion about its axis: the wire is then in pure bending along its length ``pi D n``,
    ``ktz = E I / (pi D n) = E d^4 / (64 D n)`` N m/rad (the helical torsion-spring rate,
    Wahl; design handbooks use ``E d^4 / (10.8 D n)`` per turn, an empirical allowance for
    friction 6 % softer than this theoretical value).

Design checks (:func:`design_checks`)
-------------------------------------
* spring index ``C = D / d`` (EN 13906-1 recommends 4 <= C <= 20; 4..12 is the usual
  manufacturing range, the default bounds here);
* Wahl factor ``K_w = (4C - 1)/(4C - 4) + 0.615/C`` (Wahl) and the corrected shear stress
  ``tau = K_w 8 F D / (pi d^3)``;
* static allowable ``0.45 Rm`` (Shigley's *Mechanical Engineering Design*, ch. 10, the table of
  maximum allowable torsional stresses in static service: music wire and cold-drawn carbon
  steel, set not removed);
* Goodman fatigue factor ``n_f = 1 / (tau_a / S_se + tau_m / S_su)`` with ``S_su = 0.67 Rm``
  (Shigley ch. 10), ``S_se = S_sa / (1 - S_sm / S_su)`` from Zimmerli's unpeened endurance
  data ``S_sa = 241 MPa``, ``S_sm = 379 MPa`` (Zimmerli 1957, as quoted in Shigley ch. 10);
* first surge frequency, both ends fixed against plates,
  ``f_s = (d / (2 pi n D^2)) sqrt(G / (2 rho))`` Hz, which is ``(1/2) sqrt(kzz / m_active)``
  (Shigley ch. 10, critical frequency of helical springs; Wahl, spring surge);
* buckling (EN 13906-1:2013, buckling of compression springs, from Haringx's theory):
  critical deflection
  ``s_k = L0 / (2 (1 - G/E)) [1 - sqrt(1 - (1 - G/E)/(1/2 + G/E) (pi D / (nu L0))^2)]``
  with the seating coefficient ``nu = 0.5`` (both ends fixed) or ``1`` (both hinged); a
  negative root means the spring cannot buckle;
* solid height ``n_t d`` (``n_t`` total coils, default ``n + 2``: closed ends, EN 13906-1).

Examples
--------
>>> kxx, kyy, kzz, *_ = helical_spring_rigidities(1.2e-3, 7.0e-3, 1, 2.06842e11, 7.929e10)
>>> round(kxx, 1), round(kzz, 1)
(19538.4, 7489.8)
>>> round(float(wahl_factor(8.0)), 4)
1.184
"""

from __future__ import annotations

import math

import casadi as ca

SERIES_LIMIT = 1e-4  # (u l)^2 below this: the lateral compliance from its series
STATIC_ALLOWABLE_FRACTION = 0.45
ULTIMATE_SHEAR_FRACTION = 0.67
ZIMMERLI_AMPLITUDE_PA = 241e6
ZIMMERLI_MEAN_PA = 379e6
SEATING_COEFFICIENT = {"fixed": 0.5, "hinged": 1.0}
ENDS = tuple(SEATING_COEFFICIENT)
MODELS = ("paper", "column")


def wire_second_moment(wire_diameter):
    """Second moment of area of a round wire, ``I = pi d^4 / 64`` (m^4).

    >>> round(wire_second_moment(1.2e-3) * 1e12, 6)  # mm^4, Table 1 gives 0.101788
    0.101788

    Parameters
    ----------
    wire_diameter : float or casadi.SX
        d (m).

    Returns
    -------
    float or casadi.SX
        I (m^4).
    """
    return math.pi * wire_diameter**4 / 64.0


def helical_spring_rigidities(
    wire_diameter, mean_radius, active_coils, E, G, ktx=0.0, kty=0.0, ktz=0.0
):
    """The six rigidities of a helical spring by the paper's equivalent-rod rule (numbers).

    Parameters
    ----------
    wire_diameter : float
        Wire diameter ``d`` (m).
    mean_radius : float
        Mean coil radius ``r`` (m).
    active_coils : float
        Number of active coils ``n``.
    E, G : float
        Young's and shear moduli of the wire (Pa).
    ktx, kty, ktz : float
        Flexural and torsional rigidities, given directly (N m/rad).

    Returns
    -------
    tuple of float
        ``(kxx, kyy, kzz, ktx, kty, ktz)``: N/m for the first three, N m/rad for the rest.

    Examples
    --------
    >>> [round(v, 1) for v in helical_spring_rigidities(1.2e-3, 7e-3, 1, 2.06842e11, 7.929e10)[:3]]
    [19538.4, 19538.4, 7489.8]
    """
    shear, _, axial = paper_rigidities(wire_diameter, mean_radius, active_coils, E, G)
    return (shear, shear, axial, float(ktx), float(kty), float(ktz))


def axial_rigidity(wire_diameter, mean_radius, active_coils, G):
    """``kzz = G d^4 / (64 r^3 n)`` (N/m), the same in both models.

    >>> round(axial_rigidity(1.2e-3, 7e-3, 1, 7.929e10), 1)
    7489.8

    Parameters
    ----------
    wire_diameter : float or casadi.SX
        d (m).
    mean_radius : float or casadi.SX
        r, the mean coil radius (m).
    active_coils : float or casadi.SX
        n.
    G : float or casadi.SX
        Shear modulus (Pa).

    Returns
    -------
    float or casadi.SX
        kzz (N/m).
    """
    return G * wire_diameter**4 / (64.0 * mean_radius**3 * active_coils)


def paper_rigidities(wire_diameter, mean_radius, active_coils, E, G):
    """``(kxx, kyy, kzz)`` of the equivalent-rod rule (N/m), numbers or SX.

    Parameters
    ----------
    wire_diameter : float or casadi.SX
        d (m).
    mean_radius : float or casadi.SX
        r, the mean coil radius (m).
    active_coils : float or casadi.SX
        n.
    E, G : float or casadi.SX
        Young's and shear moduli (Pa).

    Returns
    -------
    tuple
        ``(kxx, kyy, kzz)`` (N/m).
    """
    shear = E * wire_diameter**4 / (64.0 * mean_radius**3 * active_coils)
    return shear, shear, axial_rigidity(wire_diameter, mean_radius, active_coils, G)


def column_shear_rigidity(wire_diameter, mean_radius, active_coils, height, E):
    """Haringx's shear rigidity ``beta = E I l / (pi n r^3)`` (N per unit shear strain).

    Parameters
    ----------
    wire_diameter : float or casadi.SX
        d (m).
    mean_radius : float or casadi.SX
        r, the mean coil radius (m).
    active_coils : float or casadi.SX
        n.
    height : float or casadi.SX
        l, the installed height (m).
    E : float or casadi.SX
        Young's modulus (Pa).

    Returns
    -------
    float or casadi.SX
        beta (N).
    """
    return (
        E * (math.pi * wire_diameter**4 / 64.0) * height / (math.pi * active_coils * mean_radius**3)
    )


def column_bending_rigidity(wire_diameter, mean_radius, active_coils, height, E, G):
    """Haringx's bending rigidity ``alpha = 2 E G I l / (pi n r (E + 2 G))`` (N m^2).

    Parameters
    ----------
    wire_diameter : float or casadi.SX
        d (m).
    mean_radius : float or casadi.SX
        r, the mean coil radius (m).
    active_coils : float or casadi.SX
        n.
    height : float or casadi.SX
        l, the installed height (m).
    E, G : float or casadi.SX
        Young's and shear moduli (Pa).

    Returns
    -------
    float or casadi.SX
        alpha (N m^2).
    """
    inertia = math.pi * wire_diameter**4 / 64.0
    return 2 * E * G * inertia * height / (math.pi * active_coils * mean_radius * (E + 2 * G))


def _tan_series_ratio(w2):
    """``3 (tan w / w - 1) / w^2`` for small ``w^2``: ``1 + 2 w^2/5 + 17 w^4/105``."""
    return 1 + 2 * w2 / 5 + 17 * w2**2 / 105


def lateral_compliance(alpha, beta, height, axial_load, end="fixed"):
    """``1 / kxx`` of Haringx's column (m/N) under the compressive ``axial_load`` (N).

    ``end: fixed`` (parallel ends) and ``hinged`` (pump end free to turn); see the module
    docstring. Past the lateral buckling load the compliance is negative (unstable).

    Parameters
    ----------
    alpha : float or casadi.SX
        Bending rigidity (N m^2).
    beta : float or casadi.SX
        Shear rigidity (N).
    height : float or casadi.SX
        Installed height (m).
    axial_load : float or casadi.SX
        Compressive load (N).
    end : {"fixed", "hinged"}
        How the pump end is held.

    Returns
    -------
    float or casadi.SX
        1 / kxx (m/N).

    Examples
    --------
    >>> a, b, l = 2.0, 3000.0, 0.05
    >>> round(1 / float(lateral_compliance(a, b, l, 0.0)), 3) == round(1 / (l / b + l**3 / (12 * a)), 3)
    True
    """
    half = {"fixed": 2.0, "hinged": 1.0}[end]  # tan(u l / half) / (u / half)
    bend = height**3 / (12 * alpha) if end == "fixed" else height**3 / (3 * alpha)
    load_factor = 1 + axial_load / beta
    w2 = axial_load * load_factor / alpha * (height / half) ** 2
    series = height / beta + load_factor**2 * bend * _tan_series_ratio(w2)
    u = ca.sqrt(ca.fmax(axial_load * load_factor / alpha, 1e-300))
    exact = (half * load_factor * ca.tan(u * height / half) / u - height) / ca.fmax(
        axial_load, 1e-300
    )
    return ca.if_else(w2 < SERIES_LIMIT, series, exact)


def column_rigidities(
    wire_diameter, mean_radius, active_coils, installed_length, axial_load, E, G, end="fixed"
):
    """The six rigidities of ``model: column`` (N/m, N m/rad), numbers or SX.

    Parameters
    ----------
    wire_diameter, mean_radius : float or casadi.SX
        ``d`` and ``r`` (m).
    active_coils : float or casadi.SX
        ``n``.
    installed_length : float or casadi.SX
        Installed (loaded) height ``l`` (m).
    axial_load : float or casadi.SX
        Compressive axial load ``P`` on the spring at that height (N).
    E, G : float or casadi.SX
        Moduli (Pa).
    end : {"fixed", "hinged"}

    Returns
    -------
    tuple
        ``(kxx, kyy, kzz, ktx, kty, ktz)`` (casadi values; ``float()`` them for numbers).

    Examples
    --------
    >>> k = [float(v) for v in column_rigidities(1.2e-3, 7e-3, 1, 1e-4, 0.0, 2.06842e11, 7.929e10)]
    >>> round(k[0]), round(k[2], 1)  # a very short spring: the paper's shear rule
    (19538, 7489.8)
    """
    beta = column_shear_rigidity(wire_diameter, mean_radius, active_coils, installed_length, E)
    alpha = column_bending_rigidity(
        wire_diameter, mean_radius, active_coils, installed_length, E, G
    )
    lateral = 1 / lateral_compliance(alpha, beta, installed_length, axial_load, end)
    tilt = alpha / installed_length if end == "fixed" else 0 * alpha
    torsion = E * wire_diameter**4 / (64.0 * 2 * mean_radius * active_coils)
    axial = axial_rigidity(wire_diameter, mean_radius, active_coils, G)
    return (lateral, lateral, axial, tilt, tilt, torsion)


def rigidities_from_geometry(geometry, axial_load=None):
    """The six rigidities ``(kxx, kyy, kzz, ktx, kty, ktz)`` of a ``helical`` mapping by its
    ``model`` (numbers or SX entries; what a design map puts into ``p``).

    Parameters
    ----------
    geometry : mapping
        ``wire_diameter, mean_radius, active_coils, E, G`` and ``model`` (default ``paper``:
        ``ktx, kty, ktz`` given, default 0) or ``column`` (``installed_length``, ``end``).
    axial_load : float or casadi.SX, optional
        Compressive axial load (N) for ``model: column``; default the mapping's
        ``axial_load_N`` (0 when absent).

    Returns
    -------
    tuple
        ``(kxx, kyy, kzz, ktx, kty, ktz)`` (N/m, N m/rad).

    Examples
    --------
    >>> g = dict(wire_diameter=1.2e-3, mean_radius=7e-3, active_coils=1, E=2.06842e11, G=7.929e10)
    >>> [round(float(v), 1) for v in rigidities_from_geometry(g)[:3]]
    [19538.4, 19538.4, 7489.8]
    """
    g = geometry
    d, r, n, E, G = (g[k] for k in ("wire_diameter", "mean_radius", "active_coils", "E", "G"))
    if g.get("model", "paper") == "paper":
        return (
            *paper_rigidities(d, r, n, E, G),
            g.get("ktx", 0.0),
            g.get("kty", 0.0),
            g.get("ktz", 0.0),
        )
    load = g.get("axial_load_N", 0.0) if axial_load is None else axial_load
    return column_rigidities(d, r, n, g["installed_length"], load, E, G, g.get("end", "fixed"))


def spring_index(wire_diameter, mean_radius):
    """``C = D / d = 2 r / d``.

    Parameters
    ----------
    wire_diameter : float or casadi.SX
        d (m).
    mean_radius : float or casadi.SX
        r (m).

    Returns
    -------
    float or casadi.SX
        C (dimensionless).
    """
    return 2 * mean_radius / wire_diameter


def wahl_factor(index):
    """``K_w = (4C - 1)/(4C - 4) + 0.615 / C`` (Wahl, Mechanical Springs).

    >>> [round(float(wahl_factor(c)), 4) for c in (4, 8, 10)]
    [1.4038, 1.184, 1.1448]

    Parameters
    ----------
    index : float or casadi.SX
        The spring index C.

    Returns
    -------
    float or casadi.SX
        K_w.
    """
    return (4 * index - 1) / (4 * index - 4) + 0.615 / index


def shear_stress(force, wire_diameter, mean_radius):
    """Wahl-corrected shear stress ``tau = K_w 8 F D / (pi d^3)`` (Pa) under ``force`` (N).

    Parameters
    ----------
    force : float or casadi.SX
        Axial force on the spring (N).
    wire_diameter : float or casadi.SX
        d (m).
    mean_radius : float or casadi.SX
        r (m).

    Returns
    -------
    float or casadi.SX
        tau (Pa).
    """
    D = 2 * mean_radius
    return (
        wahl_factor(spring_index(wire_diameter, mean_radius))
        * 8
        * force
        * D
        / (math.pi * wire_diameter**3)
    )


def surge_frequency(wire_diameter, mean_radius, active_coils, G, density):
    """First surge frequency, both ends fixed: ``(d / (2 pi n D^2)) sqrt(G / (2 rho))`` (Hz).

    Parameters
    ----------
    wire_diameter : float or casadi.SX
        d (m).
    mean_radius : float or casadi.SX
        r, the mean coil radius (m).
    active_coils : float or casadi.SX
        n.
    G : float or casadi.SX
        Shear modulus (Pa).
    density : float or casadi.SX
        Wire density (kg/m^3).

    Returns
    -------
    float or casadi.SX
        f_s (Hz).
    """
    D = 2 * mean_radius
    return wire_diameter / (2 * math.pi * active_coils * D**2) * ca.sqrt(G / (2 * density))


def buckling_deflection(free_length, mean_radius, E, G, end="fixed"):
    """EN 13906-1 critical deflection ``s_k`` (m); ``inf`` when the spring cannot buckle.

    Parameters
    ----------
    free_length : float or casadi.SX
        L0 (m).
    mean_radius : float or casadi.SX
        r (m).
    E, G : float or casadi.SX
        Young's and shear moduli (Pa).
    end : {"fixed", "hinged"}
        How the pump end is held.

    Returns
    -------
    float or casadi.SX
        s_k (m).
    """
    nu = SEATING_COEFFICIENT[end]
    ratio = G / E
    arg = 1 - (1 - ratio) / (0.5 + ratio) * (math.pi * 2 * mean_radius / (nu * free_length)) ** 2
    s_k = free_length / (2 * (1 - ratio)) * (1 - ca.sqrt(ca.fmax(arg, 0)))
    return ca.if_else(arg > 0, s_k, ca.inf)


def goodman_factor(
    tau_amplitude,
    tau_mean,
    tensile_strength,
    endurance_amplitude=ZIMMERLI_AMPLITUDE_PA,
    endurance_mean=ZIMMERLI_MEAN_PA,
):
    """Goodman fatigue factor ``1 / (tau_a / S_se + tau_m / S_su)`` (> 1: safe).

    Parameters
    ----------
    tau_amplitude, tau_mean : float or casadi.SX
        Alternating and mean shear stress (Pa).
    tensile_strength : float or casadi.SX
        The wire's tensile strength (Pa); the ultimate shear strength S_su is
        :data:`ULTIMATE_SHEAR_FRACTION` of it.
    endurance_amplitude, endurance_mean : float
        Zimmerli's endurance point (Pa), which gives S_se.

    Returns
    -------
    float or casadi.SX
        The factor (> 1: safe).
    """
    s_su = ULTIMATE_SHEAR_FRACTION * tensile_strength
    s_se = endurance_amplitude / (1 - endurance_mean / s_su)
    return 1 / (tau_amplitude / s_se + tau_mean / s_su)


DESIGN_CHECKS = (
    "spring_index",
    "wahl_factor",
    "static_stress_Pa",
    "max_stress_Pa",
    "allowable_stress_Pa",
    "stress_ratio",
    "goodman_factor",
    "surge_frequency_Hz",
    "buckling_deflection_m",
    "buckling_ratio",
    "solid_height_m",
    "solid_clearance_m",
)


def design_checks(geometry, static_load, load_amplitude):
    """The design-check quantities of one helical spring (numbers or SX), :data:`DESIGN_CHECKS`.

    Parameters
    ----------
    geometry : mapping
        ``wire_diameter, mean_radius, active_coils, free_length, installed_length, E, G,
        density, tensile_strength`` and optional ``total_coils`` (default ``n + 2``), ``end``
        (default ``fixed``), ``allowable_stress`` (default ``0.45 tensile_strength``).
    static_load : float or casadi.SX
        Axial static load ``F_m`` (N, compressive positive).
    load_amplitude : float or casadi.SX
        Amplitude of the dynamic axial load ``F_a`` (N, zero-peak).

    Returns
    -------
    dict
        ``stress_ratio = tau(F_m + F_a) / allowable`` (<= 1 passes), ``goodman_factor`` (>= 1
        passes), ``buckling_ratio = (L0 - l) / s_k`` (< 1 passes, 0 when it cannot buckle),
        ``solid_clearance_m = l - n_t d`` (> 0 passes), and the rest as named.

    Examples
    --------
    >>> g = dict(wire_diameter=2e-3, mean_radius=8e-3, active_coils=10, free_length=0.06,
    ...          installed_length=0.05, E=206e9, G=79.3e9, density=7850, tensile_strength=1.8e9)
    >>> c = design_checks(g, 100.0, 20.0)
    >>> round(float(c["spring_index"]), 3), round(float(c["max_stress_Pa"]) / 1e6, 1)
    (8.0, 723.6)
    """
    g = geometry
    d, r, n = g["wire_diameter"], g["mean_radius"], g["active_coils"]
    end = g.get("end", "fixed")
    allowable = g.get("allowable_stress", STATIC_ALLOWABLE_FRACTION * g["tensile_strength"])
    tau_m = shear_stress(static_load, d, r)
    tau_a = shear_stress(load_amplitude, d, r)
    s_k = buckling_deflection(g["free_length"], r, g["E"], g["G"], end)
    solid = g.get("total_coils", n + 2) * d
    deflection = g["free_length"] - g["installed_length"]
    return {
        "spring_index": spring_index(d, r),
        "wahl_factor": wahl_factor(spring_index(d, r)),
        "static_stress_Pa": tau_m,
        "max_stress_Pa": tau_m + tau_a,
        "allowable_stress_Pa": allowable,
        "stress_ratio": (tau_m + tau_a) / allowable,
        "goodman_factor": goodman_factor(tau_a, tau_m, g["tensile_strength"]),
        "surge_frequency_Hz": surge_frequency(d, r, n, g["G"], g["density"]),
        "buckling_deflection_m": s_k,
        "buckling_ratio": deflection / s_k,
        "solid_height_m": solid,
        "solid_clearance_m": g["installed_length"] - solid,
    }


def surge_ratios(surge_frequency_Hz, speed, harmonics):
    """``f_s / (h Omega / 2 pi)`` for each harmonic ``h`` (a ratio near 1 is a surge risk).

    Parameters
    ----------
    surge_frequency_Hz : float
        f_s (Hz).
    speed : float
        Crank speed Omega (rad/s).
    harmonics : sequence of int
        The harmonics h.

    Returns
    -------
    list of float
        One ratio per harmonic.
    """
    return [surge_frequency_Hz / (h * speed / (2 * math.pi)) for h in harmonics]

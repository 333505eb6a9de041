"""``kind: transient``: the speed profile, the exact piston force, the integration and the
clearance, each against an independent computation.

* the exact force's Fourier coefficients at constant speed: harmonic 1 is the steady-state
  model's harmonic 1 (to 1e-12), harmonic 2 the series ``lambda + lambda^3/4 + 15 lambda^5/128``;
* at constant speed from the unloaded position the transient is the ``time_history`` kind
  (CVODES) and its exact modal solution (to 1e-8 of the peak);
* a slow ramp with damping follows the steady-state amplitude (quasi-static limit, 2 %);
* CVODES against scipy's DOP853 (rtol 1e-11) on an independent numpy right-hand side written
  from ``x_p(theta)`` by hand (to 1e-6 of the peak);
* the energy balance ``work = kinetic + elastic + dissipated`` (to 1e-7 of the larger of the
  work and the mechanical energy; CVODES at 1e-12 keeps it near 1e-8);
* the clearance excursion against the direct formula ``d = u + theta x r``;
* the resonance crossings against ``h Omega(t) = omega_j``.
"""

from __future__ import annotations

from dataclasses import replace as with_changes
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from casadi_model.assembly import (
    mass_matrix_of,
    model_for,
    parameter_vector,
    stiffness_matrix_numeric,
)
from casadi_model.errors import SolverError, StudyError
from casadi_model.loader import load_pump, load_study
from casadi_model.response import modal_damping_matrix, modal_of, steady_state
from casadi_model.studies import check_study, run_study
from casadi_model.sweeps import driven_modes
from casadi_model.time_history import exact_response, integrate
from casadi_model.transient import (
    ClearancePoint,
    SpeedProfile,
    clearance_function,
    piston_force_expr,
    transient,
    transient_model_for,
)

ROOT = Path(__file__).resolve().parents[1]
PUMP = load_pump(ROOT / "studies" / "pumps" / "baseline.yaml")
START_STOP = SpeedProfile((0.0, 0.3, 1.3, 2.8), (0.0, 361.0, 361.0, 0.0))


def exact_force_function(pump):
    """``(theta, Omega, alpha) -> F_p`` (6-vector) of the package's exact force model."""
    model = model_for(pump)
    th, w, a = ca.SX.sym("th"), ca.SX.sym("w"), ca.SX.sym("a")
    f = piston_force_expr(model, th, w, a, "exact")
    return ca.Function("f", [th, w, a, model.p], [f])


def test_profile_speed_angle_and_acceleration():
    prof = SpeedProfile((0.0, 0.3, 1.3, 2.8), (0.0, 361.0, 361.0, 0.0))
    t = np.array([0.0, 0.15, 0.3, 1.0, 2.05, 2.8, 3.0])
    assert np.allclose(prof.speed(t), [0, 180.5, 361, 361, 180.5, 0, 0])
    # angle: the area under the speed curve, in closed form
    ramp = 0.5 * 361 * 0.3
    assert np.allclose(
        prof.angle(t),
        [
            0,
            0.5 * 180.5 * 0.15,
            ramp,
            ramp + 361 * 0.7,
            ramp + 361 + 361 * 0.75 - 0.5 * 180.5 * 0.75,
            ramp + 361 + 0.5 * 361 * 1.5,
            ramp + 361 + 0.5 * 361 * 1.5,
        ],
    )
    assert np.allclose(prof.acceleration([0.1, 1.0, 2.0]), [361 / 0.3, 0, -361 / 1.5])


def test_exact_force_first_harmonic_is_the_steady_state_harmonic_1():
    f = exact_force_function(PUMP)
    p = parameter_vector(PUMP)
    n = 256
    theta = 2 * np.pi * np.arange(n) / n
    w = PUMP.excitation.speed
    F = np.asarray(f.map(n)(theta[None, :], w, 0.0, p))  # (6, n)
    coeff = 2 * np.fft.rfft(F, axis=1).real / n  # cosine coefficients
    F_1 = model_for(PUMP).evaluate("harmonic_force", p)[:, 0]
    assert np.allclose(coeff[:, 1], F_1, rtol=1e-12, atol=1e-12 * np.abs(F_1).max())
    e = PUMP.excitation
    lam = e.crank_radius / e.rod_length
    series = (lam + lam**3 / 4 + 15 * lam**5 / 128) * F_1
    assert np.allclose(coeff[:, 2], series, rtol=1e-4, atol=1e-12)
    assert np.abs(np.fft.rfft(F, axis=1).imag).max() < 1e-9 * np.abs(F).max()  # even in theta


def test_exact_force_angular_acceleration_term():
    """``m_r s'(theta) alpha``: at theta = 90 deg, ``s' = R (1 + ...)``; zero at TDC."""
    f = exact_force_function(PUMP)
    p = parameter_vector(PUMP)
    e = PUMP.excitation
    at_tdc = np.asarray(f(0.0, 0.0, 1000.0, p)).ravel()
    assert np.abs(at_tdc).max() == 0.0
    at_90 = np.asarray(f(np.pi / 2, 0.0, 1000.0, p)).ravel()
    lam = e.crank_radius / e.rod_length
    # s = R (1 - cos) + L (1 - sqrt(1 - lam^2 sin^2)); s'(pi/2) = R exactly
    assert at_90[0] == pytest.approx(e.reciprocating_mass * e.crank_radius * 1000.0, rel=1e-13)
    assert at_90[4] == pytest.approx(-e.cylinder_offset * at_90[0], rel=1e-13)
    assert lam > 0


@pytest.mark.parametrize("harmonics", [(1,), (1, 2)])
def test_constant_speed_from_unloaded_equals_time_history(harmonics):
    pump = with_changes(PUMP, excitation=with_changes(PUMP.excitation, harmonics=harmonics))
    w = pump.excitation.speed
    tr = transient(
        pump, SpeedProfile((0.0, 0.2), (w, w)), 401, force="harmonics", initial="unloaded"
    )
    th = integrate(pump, tr.t_s)
    exact = exact_response(pump, tr.t_s)
    for ref in (th, exact):
        for idx in ((0, 1, 2), (3, 4, 5)):
            peak = np.abs(ref[:, idx]).max()
            assert np.abs(tr.x[:, idx] - ref[:, idx]).max() <= 1e-8 * peak


def test_slow_ramp_follows_the_steady_state_amplitude():
    """Quasi-static limit: 5 % damping, settled at 230 rad/s, ramp to 330 rad/s over 4 s."""
    zeta = 0.05
    prof = SpeedProfile((0.0, 1.0, 5.0), (230.0, 230.0, 330.0))
    tr = transient(PUMP, prof, 20001, damping_ratio=zeta, force="harmonics")
    theta = prof.angle(tr.t_s)
    for centre in (1.5, 3.0, 4.5):
        win = np.abs(tr.t_s - centre) <= 0.05  # about 5 cycles
        A = np.column_stack(
            [np.cos(theta[win]), np.sin(theta[win]), np.ones(win.sum()), tr.t_s[win] - centre]
        )
        coef, *_ = np.linalg.lstsq(A, tr.x[win, 0], rcond=None)
        amplitude = np.hypot(coef[0], coef[1])
        ss = steady_state(PUMP, speed=float(prof.speed(centre)[0]), damping_ratio=zeta)
        assert amplitude == pytest.approx(abs(ss.amplitude[0, 0]), rel=0.02)


def numpy_rhs(pump, profile, zeta):
    """Independent right-hand side: M, K from the package, the force written here by hand."""
    M, K = mass_matrix_of(pump), stiffness_matrix_numeric(pump)
    C = modal_damping_matrix(modal_of(pump), zeta)
    e = pump.excitation
    R, L, m_r, b = e.crank_radius, e.rod_length, e.reciprocating_mass, e.cylinder_offset
    Fg = np.array([0, 0, -pump.mass.m * pump.gravity, 0, 0, 0])
    direction = np.array([1, 0, 0, 0, -b, 0])
    tk, wk = np.asarray(profile.t_s), np.asarray(profile.speed_rad_s)
    Minv = np.linalg.inv(M)

    def kinematics(t):
        i = min(np.searchsorted(tk, t, side="right") - 1, tk.size - 2)
        slope = (wk[i + 1] - wk[i]) / (tk[i + 1] - tk[i])
        dt = t - tk[i]
        areas = np.concatenate([[0], np.cumsum(0.5 * (wk[1:] + wk[:-1]) * np.diff(tk))])
        return areas[i] + wk[i] * dt + 0.5 * slope * dt**2, wk[i] + slope * dt, slope

    def rhs(t, z):
        th, w, a = kinematics(t)
        s, c = np.sin(th), np.cos(th)
        root = np.sqrt(L**2 - R**2 * s**2)
        dxp = -R * s - R**2 * s * c / root  # x_p = R cos + sqrt(L^2 - R^2 sin^2)
        ddxp = -R * c - R**2 * (c**2 - s**2) / root - R**4 * s**2 * c**2 / root**3
        F = Fg - m_r * (ddxp * w**2 + dxp * a) * direction
        x, v = z[:6], z[6:]
        return np.concatenate([v, Minv @ (F - K @ x - C @ v)])

    return rhs


@pytest.mark.parametrize("zeta", [0.0, 0.02])
def test_cvodes_against_dop853(zeta):
    prof = SpeedProfile((0.0, 0.3, 0.5), (0.0, 361.0, 300.0))
    tr = transient(PUMP, prof, 501, damping_ratio=zeta)
    rhs = numpy_rhs(PUMP, prof, zeta)
    z0 = np.concatenate([tr.static, np.zeros(6)])
    sol = solve_ivp(rhs, (0.0, 0.5), z0, method="DOP853", t_eval=tr.t_s, rtol=1e-11, atol=1e-14)
    ref = sol.y[:6].T
    for idx in ((0, 1, 2), (3, 4, 5)):
        dyn = ref[:, idx] - tr.static[list(idx)]
        assert np.abs(tr.x[:, idx] - ref[:, idx]).max() <= 1e-6 * np.abs(dyn).max()


@pytest.mark.parametrize("zeta,initial", [(0.0, "static"), (0.02, "unloaded")])
def test_energy_balance(zeta, initial):
    tr = transient(PUMP, START_STOP, 3001, damping_ratio=zeta, initial=initial)
    residual = np.abs(tr.energy_residual_J()).max()
    scale = max(np.abs(tr.work_J).max(), tr.mechanical_energy_J().max())
    assert residual <= 1e-7 * scale
    if zeta > 0:
        assert np.all(np.diff(tr.dissipated_J) >= -1e-15)
        assert tr.dissipated_J[-1] > 0


def test_clearance_excursion_direct_formula():
    pts = (
        ClearancePoint("a", (0.01, -0.02, 0.09), "radial_xy", 0.006),
        ClearancePoint("b", (0.08, 0.0, 0.0), (2.0, 0.0, 0.0), 0.005),
        ClearancePoint("c", (-0.03, 0.05, 0.02), "radial", 0.004),
        ClearancePoint("d", (0.0, 0.04, -0.05), (1.0, 1.0, -1.0), 0.004),
    )
    rng = np.random.default_rng(1)
    u = rng.normal(scale=1e-3, size=(20, 6))
    got = np.asarray(clearance_function(pts).map(20)(u.T)).T
    for i, pt in enumerate(pts):
        r = np.asarray(pt.point_m)
        d = np.array([uk[:3] + np.cross(uk[3:], r) for uk in u])
        if pt.direction == "radial_xy":
            want = np.hypot(d[:, 0], d[:, 1])
        elif pt.direction == "radial":
            want = np.linalg.norm(d, axis=1)
        else:
            n = np.asarray(pt.direction) / np.linalg.norm(pt.direction)
            want = d @ n
        assert np.allclose(got[:, i], want, rtol=1e-14, atol=1e-18)


def test_transient_excursions_are_from_static_and_match_the_trajectory():
    pt = ClearancePoint("side", (0.08, 0.0, 0.03), (1.0, 0.0, 0.0), 0.005)
    tr = transient(PUMP, SpeedProfile((0.0, 0.2), (0.0, 200.0)), 201, clearance=(pt,))
    u = tr.x - tr.static
    assert tr.excursion[0, 0] == pytest.approx(0.0, abs=1e-15)  # starts at rest, static
    assert np.allclose(tr.excursion[:, 0], u[:, 0] + 0.03 * u[:, 4], rtol=1e-14, atol=1e-18)
    summary = tr.clearance_summary()["side"]
    assert summary["margin_m"] == pytest.approx(0.005 - summary["max_excursion_m"])
    grid_max = tr.excursion[:, 0].max()  # the peak comes from the integration grid: at least it
    assert grid_max <= summary["max_excursion_m"] <= grid_max * (1 + 2e-2)  # 16 a period


def test_peak_and_verdict_come_from_the_integrator_not_the_output_grid():
    """Three output samples over a run-up through the resonances: the same peak (and knock
    verdict) as a finely sampled run, and a warning that the table misses the motion."""
    pt = ClearancePoint("side", (0.08, 0.0, 0.0), (1.0, 0.0, 0.0), 0.0)
    profile = SpeedProfile((0.0, 0.3), (0.0, 361.0))
    coarse = transient(PUMP, profile, 3, clearance=(pt,))
    fine = transient(PUMP, profile, 6001, clearance=(pt,))
    assert coarse.resolution.under_resolved and coarse.resolution.fine > 500
    assert not fine.resolution.under_resolved
    c, f = coarse.clearance_summary()["side"], fine.clearance_summary()["side"]
    assert c["max_excursion_m"] == pytest.approx(f["max_excursion_m"], rel=1e-6)
    assert c["time_of_max_s"] == pytest.approx(f["time_of_max_s"], abs=1e-5)
    assert fine.excursion[:, 0].max() == pytest.approx(f["max_excursion_m"], rel=1e-3)
    assert coarse.excursion[:, 0].max() < 0.5 * c["max_excursion_m"]  # what the grid alone saw
    gap = 0.9 * c["max_excursion_m"]  # a gap the grid would have called clear
    knocked = transient(
        PUMP, profile, 3, clearance=(ClearancePoint("side", pt.point_m, pt.direction, gap),)
    )
    assert knocked.clearance_summary()["side"]["knocks"]


def test_crossings_at_h_omega_equal_natural_frequency():
    tr = transient(PUMP, START_STOP, 101)
    modal = modal_of(PUMP)
    assert tr.crossings
    for c in tr.crossings:
        assert c["harmonic"] * START_STOP.speed(c["t_s"])[0] == pytest.approx(
            c["omega_rad_s"], rel=1e-12
        )
        assert modal.omega_rad_s[c["mode"] - 1] == c["omega_rad_s"]
        assert c["phase"] == ("run_up" if c["t_s"] < 0.3 else "coast_down")
    # every driven mode lies below 361 rad/s, so h = 1 and h = 2
    # each cross it once up and once down; the y-block modes (not driven by the x force) never
    keys = {(c["mode"], c["harmonic"], c["phase"]) for c in tr.crossings}
    assert len(keys) == len(tr.crossings)
    driven = driven_modes(modal, np.array([1.0, 0, 0, 0, -PUMP.excitation.cylinder_offset, 0]))
    assert {c["mode"] for c in tr.crossings} == {int(j) + 1 for j in np.flatnonzero(driven)}
    assert 0 < driven.sum() < 6
    assert len(tr.crossings) == 2 * 2 * driven.sum()


def test_harmonics_model_uses_only_the_pump_harmonics():
    tr = transient(PUMP, START_STOP, 101, force="harmonics")
    assert {c["harmonic"] for c in tr.crossings} == {1}


def test_failed_integration_is_a_solver_error():
    with pytest.raises(SolverError, match="CVODES failed.*CV_"):
        transient(PUMP, SpeedProfile((0.0, 0.1), (0.0, 300.0)), 11, reltol=1e-30, abstol=1e-30)


def test_integrator_has_sensitivities():
    """The integrator is a CasADi Function: d x(T) / d p by algorithmic differentiation,
    checked against a central difference in the crank radius."""
    from casadi_model.transient import integrator_for

    prof = SpeedProfile((0.0, 0.05), (0.0, 300.0))
    tm = transient_model_for(PUMP, prof)
    f = integrator_for(tm, [0.0, 0.05], reltol=1e-12, abstol=1e-15)
    p = parameter_vector(PUMP)
    P = np.concatenate([p, prof.parameters(), np.zeros(36), [0.0]])
    z0 = np.zeros(12)
    P_sym = ca.MX.sym("P", P.size)
    xf = f(x0=z0, p=P_sym)["xf"]
    jac = ca.Function("j", [P_sym], [ca.jacobian(xf, P_sym)])
    J = np.asarray(jac(P))
    k = 10  # excitation.crank_radius
    h = 1e-4 * P[k]  # larger steps see the integration noise (about 1e-9 relative)
    up, down = P.copy(), P.copy()
    up[k] += h
    down[k] -= h
    fd = (np.asarray(f(x0=z0, p=up)["xf"]) - np.asarray(f(x0=z0, p=down)["xf"])).ravel() / (2 * h)
    assert np.allclose(J[:, k], fd, rtol=1e-4, atol=1e-6 * np.abs(fd).max())


# ------------------------------------------------------------------ the study kind


def test_start_stop_study_runs_and_reports():
    study = load_study(ROOT / "studies" / "start_stop.yaml")
    study = with_changes(study, settings={**study.settings, "samples": 2001})
    result = run_study(study)
    frame = result.to_pandas("transient")
    assert list(frame.columns) == [
        "t_s",
        "speed_rad_s",
        "x_m",
        "y_m",
        "z_m",
        "thx_rad",
        "thy_rad",
        "thz_rad",
        "motor_top_excursion_m",
        "crankcase_side_excursion_m",
        "transmitted_force_N",
    ]
    s = result.summary
    for name in ("motor_top", "crankcase_side"):
        c = s["clearance"][name]
        assert c["margin_m"] == pytest.approx(c["gap_m"] - c["max_excursion_m"])
        table_max = frame[f"{name}_excursion_m"].max()  # the peak is the integrator's: higher
        assert table_max <= c["max_excursion_m"] <= table_max * (1 + 2e-2)
    assert s["transmitted_force"]["peak_N"] == frame["transmitted_force_N"].max()
    assert {c["phase"] for c in s["crossings"]} == {"run_up", "coast_down"}
    assert s["energy_balance"]["relative"] < 1e-7
    assert set(result.figures) == {"excursion_time", "excursion_speed"}


def _study_with(**settings):
    study = load_study(ROOT / "studies" / "start_stop.yaml")
    return with_changes(study, settings={**study.settings, **settings})


@pytest.mark.parametrize(
    "settings,key",
    [
        (
            {"profile": [{"t_s": 0.0, "speed_rad_s": 0.0}, {"t_s": 0.0, "speed_rad_s": 1.0}]},
            "profile[1].t_s",
        ),
        (
            {
                "clearance": [
                    {"name": "a", "point_m": [0, 0, 0], "direction": [0, 0, 0], "gap_m": 0.001}
                ]
            },
            "clearance[0].direction",
        ),
        (
            {
                "clearance": [
                    {"name": "a", "point_m": [0, 0, 0], "direction": "axial", "gap_m": 0.001}
                ]
            },
            "clearance[0].direction",
        ),
        (
            {
                "clearance": [
                    {"name": "a", "point_m": [0, 0, 0], "direction": "radial", "gap_m": 0.001},
                    {"name": "a", "point_m": [0, 0, 0], "direction": "radial", "gap_m": 0.001},
                ]
            },
            "clearance[1].name",
        ),
    ],
)
def test_runtime_checks_are_study_errors(settings, key):
    with pytest.raises(StudyError) as info:
        check_study(_study_with(**settings))
    assert info.value.key == key

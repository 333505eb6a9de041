"""Helical springs from their geometry: the paper's equivalent-rod rule, the
Haringx equivalent column, and the design checks, against hand calculations and an independent
numerical solution of the column's equations."""

import math

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from casadi_model import helical as hx
from casadi_model.errors import StudyError
from casadi_model.loader import pump_from_mapping
from casadi_model.pump import pump_to_mapping

E, G = 206842e6, 79290e6
TABLE1 = {"wire_diameter": 1.2e-3, "mean_radius": 7.0e-3, "active_coils": 1, "E": E, "G": G}
# a steel spring for hand calculations: d = 2 mm, D = 16 mm (C = 8), 10 active coils
HAND = {
    "wire_diameter": 2e-3,
    "mean_radius": 8e-3,
    "active_coils": 10,
    "free_length": 0.06,
    "installed_length": 0.05,
    "E": 206e9,
    "G": 79.3e9,
    "density": 7850.0,
    "tensile_strength": 1.8e9,
}


def column(l, P=0.0, end="fixed", geom=TABLE1, n=None):
    g = {**geom, **({"active_coils": n} if n else {})}
    return [
        float(v)
        for v in hx.column_rigidities(
            g["wire_diameter"], g["mean_radius"], g["active_coils"], l, P, g["E"], g["G"], end
        )
    ]


def test_paper_model_reproduces_table1_rigidities():
    kxx, kyy, kzz, *_ = hx.helical_spring_rigidities(**TABLE1)
    assert round(kxx, 1) == 19538.4 and round(kzz, 1) == 7489.8 and kyy == kxx


def test_springs_module_re_exports_the_paper_rule():
    from casadi_model import springs

    assert springs.helical_spring_rigidities is hx.helical_spring_rigidities


@pytest.mark.parametrize(
    "l, P, end", [(0.01, 0.0, "fixed"), (0.05, 3.0, "fixed"), (0.03, 1.0, "hinged")]
)
def test_axial_rigidity_is_the_same_in_both_models(l, P, end):
    paper = hx.helical_spring_rigidities(**TABLE1)[2]
    assert column(l, P, end)[2] == pytest.approx(paper, rel=1e-15)
    D, d = 14e-3, 1.2e-3
    assert paper == pytest.approx(G * d**4 / (8 * D**3), rel=1e-14)


def test_short_spring_tends_to_the_papers_shear_rule():
    paper = hx.helical_spring_rigidities(**TABLE1)[0]
    ratios = [column(l)[0] / paper for l in (1e-2, 1e-3, 1e-4, 1e-5)]
    assert all(r < 1 for r in ratios) and np.all(np.diff(ratios) > 0)
    assert ratios[-1] == pytest.approx(1.0, abs=1e-6)


def test_tall_spring_tends_to_bending():
    g = {**TABLE1, "active_coils": 10}
    for l in (0.5, 2.0, 8.0):
        beta = hx.column_shear_rigidity(1.2e-3, 7e-3, 10, l, E)
        alpha = hx.column_bending_rigidity(1.2e-3, 7e-3, 10, l, E, G)
        bending = 12 * alpha / l**3
        share = column(l, geom=g)[0] / bending
        assert share == pytest.approx(1 / (1 + 12 * alpha / (beta * l**2)), rel=1e-12)
    assert (
        column(8.0, geom=g)[0]
        / (12 * hx.column_bending_rigidity(1.2e-3, 7e-3, 10, 8.0, E, G) / 8.0**3)
        > 0.9999
    )


def test_bending_rigidity_from_the_coil_energy():
    # a coil under a moment M: wire in bending M cos(phi) and torsion M sin(phi), J = 2 I;
    # rotation per coil pi D M (1/(E I) + 1/(G J)) / 2, for n coils over height l
    d, r, n, l = 1.2e-3, 7e-3, 6, 0.04
    inertia = math.pi * d**4 / 64
    per_coil = math.pi * 2 * r / 2 * (1 / (E * inertia) + 1 / (G * 2 * inertia))
    assert hx.column_bending_rigidity(d, r, n, l, E, G) == pytest.approx(
        l / (n * per_coil), rel=1e-14
    )


def haringx_compliance_by_shooting(alpha, beta, l, P, end):
    """Haringx's column solved numerically: alpha psi' = M0 + Q (l - x) + P (y_l - y),
    y' = psi + (Q + P psi) / beta, y(0) = psi(0) = 0; fixed: psi(l) = 0, hinged: M0 = 0."""
    Q = 1.0

    def end_state(y_l, M0):
        rhs = lambda x, s: [
            s[1] + (Q + P * s[1]) / beta,
            (M0 + Q * (l - x) + P * (y_l - s[0])) / alpha,
        ]
        sol = solve_ivp(rhs, (0, l), [0.0, 0.0], rtol=1e-12, atol=1e-16)
        return sol.y[:, -1]

    base = end_state(0.0, 0.0)
    dy = end_state(1.0, 0.0) - base
    dm = end_state(0.0, 1.0) - base
    if end == "fixed":  # y(l) = y_l, psi(l) = 0
        A = np.array([[dy[0] - 1, dm[0]], [dy[1], dm[1]]])
        y_l, _ = np.linalg.solve(A, -base)
    else:
        y_l = -base[0] / (dy[0] - 1)
    return y_l / Q


@pytest.mark.parametrize("end", ["fixed", "hinged"])
@pytest.mark.parametrize("P_share", [0.0, 1e-6, 0.3, 0.8])
def test_lateral_rigidity_matches_a_numerical_solution_of_haringx_column(end, P_share):
    d, r, n, l = 1.2e-3, 7e-3, 8, 0.05
    alpha = hx.column_bending_rigidity(d, r, n, l, E, G)
    beta = hx.column_shear_rigidity(d, r, n, l, E)
    # P as a share of the sway buckling load (u l = pi fixed, pi / 2 hinged), u^2 = P(1+P/b)/a
    target = (math.pi if end == "fixed" else math.pi / 2) / l
    p_cr = (-1 + math.sqrt(1 + 4 * alpha * target**2 / beta)) / (2 / beta)
    P = P_share * p_cr
    ours = float(hx.lateral_compliance(alpha, beta, l, P, end))
    assert ours == pytest.approx(haringx_compliance_by_shooting(alpha, beta, l, P, end), rel=1e-7)


def test_lateral_compliance_is_continuous_across_the_series_switch():
    alpha, beta, l = 2e-3, 40.0, 0.05
    p_switch = hx.SERIES_LIMIT * alpha / (l / 2) ** 2  # approximately where it switches
    values = [
        float(hx.lateral_compliance(alpha, beta, l, p, "fixed"))
        for p in (p_switch * 0.999, p_switch * 1.001)
    ]
    assert values[0] == pytest.approx(values[1], rel=1e-5)


def test_axial_load_softens_the_lateral_rigidity():
    k = [column(0.04, P, geom={**TABLE1, "active_coils": 6})[0] for P in (0.0, 5.0, 10.0)]
    assert k[0] > k[1] > k[2] > 0


def test_column_torsion_and_tilt():
    d, r, n, l = 1.2e-3, 7e-3, 4, 0.03
    k = column(l, geom=TABLE1, n=n)
    assert k[5] == pytest.approx(E * d**4 / (64 * 2 * r * n), rel=1e-14)
    assert k[3] == k[4] == pytest.approx(hx.column_bending_rigidity(d, r, n, l, E, G) / l)
    assert column(l, end="hinged", n=n)[3] == 0.0


def test_column_rigidities_are_casadi_functions_of_the_geometry():
    x = ca.SX.sym("x", 4)  # d, r, n, l
    k = ca.vertcat(*hx.column_rigidities(x[0], x[1], x[2], x[3], 2.0, E, G))
    f = ca.Function("k", [x], [k, ca.jacobian(k, x)])
    val, jac = f([1.2e-3, 7e-3, 6, 0.04])
    np.testing.assert_allclose(np.asarray(val).ravel(), column(0.04, 2.0, n=6), rtol=1e-14)
    assert np.all(np.isfinite(np.asarray(jac)))


# ------------------------------------------------------------------- design checks (by hand)
def test_wahl_factor_table_values():
    # Wahl's factor as tabulated (Wahl, Mechanical Springs, ch. 2): C = 4, 6, 8, 10
    # by hand: 15/12 + 0.615/4, 23/20 + 0.615/6, 31/28 + 0.615/8, 39/36 + 0.615/10
    values = [float(hx.wahl_factor(c)) for c in (4, 6, 8, 10)]
    np.testing.assert_allclose(values, [1.40375, 1.2525, 1.184018, 1.144833], rtol=1e-6)


def test_design_checks_against_hand_calculation():
    c = {k: float(v) for k, v in hx.design_checks(HAND, 100.0, 20.0).items()}
    assert c["spring_index"] == 8.0  # D / d = 16 / 2
    assert c["wahl_factor"] == pytest.approx(31 / 28 + 0.615 / 8, rel=1e-15)  # 1.184018
    # tau_m = 1.184018 * 8 * 100 N * 0.016 m / (pi * (0.002 m)^3) = 603.0 MPa
    assert c["static_stress_Pa"] == pytest.approx(603.015e6, rel=1e-6)
    # tau at 120 N: 723.6 MPa, against 0.45 * 1800 MPa = 810 MPa
    assert c["max_stress_Pa"] == pytest.approx(723.618e6, rel=1e-6)
    assert c["stress_ratio"] == pytest.approx(723.618 / 810, rel=1e-6)
    # Goodman: S_su = 0.67 * 1800 = 1206 MPa, S_se = 241 / (1 - 379/1206) = 351.45 MPa,
    # n_f = 1 / (120.603/351.45 + 603.015/1206) = 1.18599
    assert c["goodman_factor"] == pytest.approx(1.18599, rel=1e-5)
    # surge: (0.002 / (2 pi 10 0.016^2)) sqrt(79.3e9 / (2 * 7850)) = 279.45 Hz
    assert c["surge_frequency_Hz"] == pytest.approx(279.445, rel=1e-5)
    # solid height (10 + 2) * 2 mm = 24 mm, clearance 50 - 24 = 26 mm
    assert c["solid_height_m"] == pytest.approx(0.024) and c["solid_clearance_m"] == pytest.approx(
        0.026
    )
    # L0 = 60 mm with D = 16 mm and fixed ends cannot buckle (negative root)
    assert math.isinf(c["buckling_deflection_m"]) and c["buckling_ratio"] == 0.0


def test_surge_frequency_is_half_the_root_of_rate_over_active_mass():
    d, r, n, rho = 2e-3, 8e-3, 10, 7850.0
    k = hx.axial_rigidity(d, r, n, 79.3e9)
    mass = rho * math.pi * d**2 / 4 * math.pi * 2 * r * n
    assert float(hx.surge_frequency(d, r, n, 79.3e9, rho)) == pytest.approx(
        0.5 * math.sqrt(k / mass), rel=1e-14
    )


def test_buckling_of_a_slender_spring_by_hand():
    # EN 13906-1: L0 = 0.2 m, D = 16 mm, nu = 0.5: root of 1 - (1 - G/E)/(0.5 + G/E) (pi D/(nu L0))^2
    s_k = float(hx.buckling_deflection(0.2, 8e-3, 206e9, 79.3e9, "fixed"))
    assert s_k == pytest.approx(0.014964, rel=1e-4)
    assert float(hx.buckling_deflection(0.2, 8e-3, 206e9, 79.3e9, "hinged")) < s_k


def test_surge_ratios():
    assert [round(float(v), 6) for v in hx.surge_ratios(100.0, 2 * math.pi * 50, (1, 2))] == [
        2.0,
        1.0,
    ]


# ------------------------------------------------------------------------ pump files
def helical_pump(baseline_pump, **helical):
    data = pump_to_mapping(baseline_pump)
    for s in data["springs"][:4]:
        del s["rigidity"]
        s["helical"] = {"wire_diameter": 1.2e-3, "mean_radius": 7e-3, "active_coils": 1, **helical}
    return data


def test_column_springs_in_a_pump_file_get_their_installed_state(baseline_pump):
    data = helical_pump(
        baseline_pump,
        model="column",
        free_length=0.03,
        material={"E": E, "G": G, "density": 7850, "tensile_strength": 1.8e9},
    )
    pump = pump_from_mapping(data, "p.yaml")
    s = pump.springs[0]
    P = s.helical["axial_load_N"]
    assert 0 < P < baseline_pump.mass.m * 9.81
    assert s.helical["installed_length"] == pytest.approx(0.03 - P / s.rigidity.kzz)
    expected = column(s.helical["installed_length"], P)
    np.testing.assert_allclose(s.rigidity.as_tuple(), expected, rtol=1e-14)
    # the load is the static share of the pump with these very rigidities (a fixed point)
    from casadi_model.assembly import static_axial_loads

    assert static_axial_loads(pump)[0] == pytest.approx(P, rel=1e-12)
    assert sum(static_axial_loads(pump)[:4]) < baseline_pump.mass.m * 9.81
    assert s.rigidity.kzz == pytest.approx(7489.8, abs=0.05)


def test_paper_model_with_material_keeps_todays_rigidities(baseline_pump):
    data = helical_pump(baseline_pump, material={"E": E, "G": G}, ktx=1.1551, kty=1.1551, ktz=0)
    pump = pump_from_mapping(data, "p.yaml")
    assert pump.springs[0].rigidity.kxx == pytest.approx(19538.4, abs=0.05)


@pytest.mark.parametrize(
    "helical, key, words",
    [
        (
            {"mean_radius": 40e-3, "E": E, "G": G, "ktx": 0, "kty": 0, "ktz": 0},
            "springs[0].helical.mean_radius",
            "spring index",
        ),
        (
            {"mean_radius": 0.5e-3, "E": E, "G": G, "ktx": 0, "kty": 0, "ktz": 0},
            "springs[0].helical.mean_radius",
            "within 1..30",
        ),
        (
            {"material": {"E": E, "G": G, "density": 0}, "model": "column", "free_length": 0.03},
            "springs[0].helical.material.density",
            "density > 0",
        ),
        (
            {
                "material": {"E": E, "G": G, "tensile_strength": -1},
                "model": "column",
                "free_length": 0.03,
            },
            "springs[0].helical.material.tensile_strength",
            "strength > 0",
        ),
        ({"E": E, "G": G, "model": "column"}, "springs[0].helical.free_length", "missing key"),
        ({"G": G, "ktx": 0, "kty": 0, "ktz": 0}, "springs[0].helical.E", "missing key"),
        ({"E": E, "G": G}, "springs[0].helical.ktx", "model: paper"),
        (
            {"E": E, "G": G, "model": "column", "end": "welded", "free_length": 0.03},
            "springs[0].helical.end",
            "'fixed', 'hinged'",
        ),
    ],
)
def test_bad_helical_keys_are_one_line_errors(baseline_pump, helical, key, words):
    data = helical_pump(baseline_pump, **helical)
    with pytest.raises(StudyError) as err:
        pump_from_mapping(data, "pump.yaml")
    msg = str(err.value)
    assert msg.startswith(f"pump.yaml: {key}: ") and words in msg and "\n" not in msg


def test_helical_design_frame_of_a_column_pump(baseline_pump):
    from casadi_model.response import helical_design_frame, steady_state

    data = helical_pump(
        baseline_pump,
        model="column",
        free_length=0.03,
        material={"E": E, "G": G, "density": 7850, "tensile_strength": 1.8e9},
    )
    pump = pump_from_mapping(data, "p.yaml")
    r = steady_state(pump)
    frame = helical_design_frame(pump, r)
    assert list(frame.spring) == ["spring1", "spring2", "spring3", "spring4"]
    row = frame.iloc[0]
    s = pump.springs[0]
    assert row.axial_load_N == s.helical["axial_load_N"]
    assert row.load_amplitude_N == pytest.approx(abs(r.spring_forces[0, 2, 0]), rel=1e-12)
    by_hand = float(hx.shear_stress(row.axial_load_N + row.load_amplitude_N, 1.2e-3, 7e-3))
    assert row.max_stress_Pa == pytest.approx(by_hand, rel=1e-12)
    assert row.surge_ratio_h1 == pytest.approx(row.surge_frequency_Hz / (361.0 / (2 * math.pi)))
    assert row.solid_clearance_m == pytest.approx(s.helical["installed_length"] - 3 * 1.2e-3)


def test_given_installed_length_sets_the_preload(baseline_pump):
    data = helical_pump(
        baseline_pump, model="column", free_length=0.03, installed_length=0.025, E=E, G=G
    )
    s = pump_from_mapping(data, "p.yaml").springs[0]
    assert s.helical["axial_load_N"] == pytest.approx(s.rigidity.kzz * 0.005)
    np.testing.assert_allclose(
        s.rigidity.as_tuple(), column(0.025, s.rigidity.kzz * 0.005), rtol=1e-14
    )


def test_rigidities_from_geometry_dispatch_on_the_model():
    g = {**TABLE1, "ktx": 1.1551, "kty": 1.1551, "ktz": 0.0}
    assert tuple(float(v) for v in hx.rigidities_from_geometry(g)) == pytest.approx(
        hx.helical_spring_rigidities(**g)
    )
    c = {**TABLE1, "model": "column", "installed_length": 0.02, "end": "hinged"}
    np.testing.assert_allclose(
        [float(v) for v in hx.rigidities_from_geometry(c, 3.0)],
        column(0.02, 3.0, "hinged"),
        rtol=1e-15,
    )
    x = ca.SX.sym("d")
    k = ca.vertcat(*hx.rigidities_from_geometry({**c, "wire_diameter": x}, 3.0))
    assert float(ca.Function("k", [x], [k])(1.2e-3)[0]) == pytest.approx(
        column(0.02, 3.0, "hinged")[0]
    )

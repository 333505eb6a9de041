"""Steady-state response: CasADi Function against direct numpy solves, damping, resonance
refusal, spring forces, the response study's outputs."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from casadi_model.assembly import model_for, parameter_vector
from casadi_model.cli import main
from casadi_model.energy import ENERGY_OUTPUTS, energies
from casadi_model.errors import ModelError
from casadi_model.loader import load_pump, load_study
from casadi_model.response import modal_damping_matrix, modal_of, steady_state

ROOT = Path(__file__).parents[1]
PUMP = ROOT / "studies" / "pumps" / "baseline.yaml"


@pytest.fixture(scope="module")
def pump():
    return load_pump(PUMP)


def random_pump(pump, rng):
    """The baseline with random rigidities and positions of springs 1-4 and random harmonics."""
    scale = rng.uniform(0.5, 2.0, 3)
    p = pump.with_rigidity(
        "suspension", {"kxx": 19538 * scale[0], "kyy": 19538 * scale[1], "kzz": 7490 * scale[2]}
    )
    p = p.with_spring_parameter("shockloop", "rx", rng.uniform(-0.01, 0.01))
    p = p.with_spring_parameter("shockloop", "ry", rng.uniform(-0.01, 0.01))
    return p.with_excitation(harmonics=[(1,), (1, 2), (2,)][rng.integers(3)])


def matrices(pump):
    model = model_for(pump)
    p = parameter_vector(pump)
    return (
        model.evaluate("mass_matrix", p),
        model.evaluate("stiffness_matrix", p),
        model.evaluate("gravity_force", p).ravel(),
        model.evaluate("harmonic_force", p),
    )


def test_steady_state_matches_numpy_solve_random_pumps(pump):
    rng = np.random.default_rng(3)
    for _ in range(12):
        pu = random_pump(pump, rng)
        speed = rng.uniform(10.0, 450.0)
        zeta = [0.0, 0.05][rng.integers(2)]
        r = steady_state(pu, speed, zeta)
        M, K, Fg, Fh = matrices(pu.with_excitation(speed=speed))
        C = modal_damping_matrix(modal_of(pu), zeta)
        np.testing.assert_allclose(r.static, np.linalg.solve(K, Fg), rtol=1e-10, atol=1e-16)
        for j, h in enumerate(pu.excitation.harmonics):
            w = h * speed
            X = np.linalg.solve(K - w**2 * M + 1j * w * C, Fh[:, j])
            np.testing.assert_allclose(r.amplitude[:, j], X, rtol=1e-9, atol=1e-15)
            np.testing.assert_allclose(
                r.transmitted[:, j], (K + 1j * w * C) @ X, rtol=1e-9, atol=1e-12
            )


def test_undamped_energies_equal_energy_function(pump):
    rng = np.random.default_rng(5)
    for _ in range(5):
        pu = random_pump(pump, rng).with_excitation(speed=rng.uniform(20, 450))
        r = steady_state(pu)
        ref = energies(pu)
        for k in ENERGY_OUTPUTS:
            assert r.energy[k] == pytest.approx(ref[k], rel=1e-10), k


def test_energy_conventions_by_hand(pump):
    r = steady_state(pump, damping_ratio=0.1)
    M, K, _, _ = matrices(pump)
    w = pump.excitation.speed
    x = r.static + r.amplitude[:, 0].real  # displacement at TDC, t = 0
    assert r.energy["paper_kinetic_J"] == pytest.approx(w**2 / 2 * x @ M @ x, rel=1e-10)
    X = r.amplitude[:, 0]
    ke = w**2 / 4 * np.real(X.conj() @ M @ X)
    assert r.energy["cycle_mean_kinetic_J"] == pytest.approx(ke, rel=1e-10)
    # cycle mean of (1/2) w^2 x'^T M x' sampled over one period equals the formula
    t = np.linspace(0, 2 * np.pi / w, 2001)[:-1]
    v = np.real(1j * w * np.exp(1j * w * t)[:, None] * X)
    assert np.mean(0.5 * np.einsum("ti,ij,tj->t", v, M, v)) == pytest.approx(ke, rel=1e-9)


def test_paper_energies_baseline(pump):
    r = steady_state(pump)
    assert r.energy["paper_kinetic_J"] == pytest.approx(1.051, rel=0.003)
    assert r.energy["paper_potential_J"] == pytest.approx(0.0496, rel=0.003)


def test_time_reconstruction_solves_equation_of_motion(pump):
    pu = pump.with_excitation(harmonics=(1, 2))
    r = steady_state(pu)
    M, K, Fg, Fh = matrices(pu)
    t = np.linspace(0, 0.05, 7)
    x = r.displacement(t)
    w = pu.excitation.speed
    acc = sum(
        -((h * w) ** 2) * np.outer(np.cos(h * w * t), r.amplitude[:, j].real)
        for j, h in enumerate(pu.excitation.harmonics)
    )
    force = Fg + sum(
        np.outer(np.cos(h * w * t), Fh[:, j]) for j, h in enumerate(pu.excitation.harmonics)
    )
    np.testing.assert_allclose(acc @ M + x @ K, force, atol=1e-9 * np.abs(force).max())
    np.testing.assert_allclose(x[0], r.static + r.amplitude.real.sum(axis=1))


def test_spring_forces_sum_to_transmitted_force(pump):
    r = steady_state(pump)
    np.testing.assert_allclose(r.spring_forces.sum(axis=0), r.transmitted[0:3], rtol=1e-10)
    assert set(r.spring_force_frame().spring) == {s.name for s in pump.springs}


def test_resonance_refused_naming_the_mode(pump):
    modal = modal_of(pump)
    j = int(np.argmax(modal.omega_rad_s))
    with pytest.raises(ModelError, match=f"mode {j + 1}"):
        steady_state(pump, modal.omega_rad_s[j] * (1 + 5e-10))
    steady_state(pump, modal.omega_rad_s[j] * (1 + 1e-6))  # just outside: fine
    steady_state(pump, modal.omega_rad_s[j], damping_ratio=0.01)  # damped: finite
    with pytest.raises(ModelError, match="harmonic 2"):
        steady_state(pump.with_excitation(harmonics=(1, 2)), modal.omega_rad_s[j] / 2)


def test_response_study_cli(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["run", str(ROOT / "studies" / "response_baseline.yaml"), "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    for key in ("speed_rad_s", "static_displacement", "amplitude", "energy", "transmitted"):
        assert key in s
    assert len(s["static_displacement"]) == 6 and len(s["amplitude"]) == 1
    assert set(s["energy"]) == {"paper", "cycle_mean"}
    assert set(s["energy"]["paper"]) == {"kinetic_J", "potential_J", "total_J"}
    assert set(s["transmitted"]) >= {"force_N", "moment_Nm"}
    assert s["paper_comparison"]["miss"] == 0
    header = (out / "response.csv").read_text().splitlines()[0]
    assert header == "harmonic,x_m,y_m,z_m,thx_rad,thy_rad,thz_rad"
    assert "-0," not in (out / "response.csv").read_text()


def test_response_study_at_resonance_exits_2(tmp_path, pump, capsys):
    w = float(modal_of(pump).omega_rad_s.max())
    study = tmp_path / "res.yaml"
    study.write_text(f"kind: response\ntitle: t\npump: {PUMP}\nspeed: {w!r}\n")
    assert main(["run", str(study), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "natural frequency mode" in err and "Traceback" not in err
    study.write_text(f"kind: response\ntitle: t\npump: {PUMP}\ndamping_ratio: 1.5\n")
    assert main(["check", str(study)]) == 2
    assert "damping_ratio" in capsys.readouterr().err


def test_damped_study_reports_phase(tmp_path):
    study = tmp_path / "d.yaml"
    study.write_text(f"kind: response\ntitle: t\npump: {PUMP}\ndamping_ratio: 0.05\n")
    assert main(["run", str(study), "--out", str(tmp_path / "o")]) == 0
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert len(s["phase_rad"]) == 1 and min(s["amplitude"][0]) >= 0
    assert load_study(study).settings["damping_ratio"] == 0.05

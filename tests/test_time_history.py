"""Time histories: CVODES against the exact modal solution, the exact solution against the
equation of motion, and the time_history study's outputs."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from casadi_model.assembly import model_for, parameter_vector
from casadi_model.cli import main
from casadi_model.loader import load_pump
from casadi_model.time_history import TIME_COLUMNS, exact_response, integrate, time_history

ROOT = Path(__file__).parents[1]
PUMP = ROOT / "studies" / "pumps" / "baseline.yaml"


@pytest.fixture(scope="module")
def pump():
    return load_pump(PUMP)


def test_integrator_matches_exact_solution(pump):
    th = time_history(pump, 0.5, 2001)
    err = th.max_error_relative()
    assert err["translations"] < 1e-8 and err["rotations"] < 1e-8


def test_integrator_matches_exact_two_harmonics_modified_pump(pump):
    pu = pump.with_rigidity("suspension", {"kzz": 12000.0, "kxx": 30000.0})
    pu = pu.with_spring_parameter("shockloop", "ry", 0.006).with_excitation(harmonics=(1, 2))
    th = time_history(pu, 0.3, 1501)
    assert max(th.max_error_relative().values()) < 1e-8
    assert th.peak()["y"] > 1e-7  # ry != 0 couples the y block: a non-trivial check


def test_loose_tolerance_is_detected(pump):
    t = np.linspace(0, 0.3, 301)
    loose = integrate(pump, t, reltol=1e-4, abstol=1e-8)
    exact = exact_response(pump, t)
    assert np.abs(loose - exact).max() / np.abs(exact).max() > 1e-8


def test_exact_solution_solves_equation_of_motion(pump):
    pu = pump.with_excitation(harmonics=(1, 2))
    model = model_for(pu)
    p = parameter_vector(pu)
    M, K = model.evaluate("mass_matrix", p), model.evaluate("stiffness_matrix", p)
    Fg, Fh = model.evaluate("gravity_force", p).ravel(), model.evaluate("harmonic_force", p)
    h = 1e-5
    t = np.array([0.0123, 0.0771, 0.2])
    x = exact_response(pu, np.concatenate([t - h, t, t + h])).reshape(3, t.size, 6)
    acc = (x[0] - 2 * x[1] + x[2]) / h**2
    w = pu.excitation.speed
    force = Fg + np.cos(np.outer(t, [w, 2 * w])) @ Fh.T
    resid = acc @ M + x[1] @ K - force
    assert np.abs(resid).max() < 1e-4 * np.abs(force).max()
    x0 = exact_response(pu, np.array([0.0, h]))
    assert np.abs(x0[0]).max() == 0.0 and np.abs(x0[1]).max() < 1e-8  # at rest at t = 0


def test_time_history_study(tmp_path):
    out = tmp_path / "th"
    assert main(["run", str(ROOT / "studies" / "time_history.yaml"), "--out", str(out)]) == 0
    frame = pd.read_csv(out / "time_history.csv")
    assert (
        tuple(frame.columns)
        == TIME_COLUMNS
        == ("t_s", "x_m", "y_m", "z_m", "thx_rad", "thy_rad", "thz_rad")
    )
    s = json.loads((out / "summary.json").read_text())
    assert s["agrees_with_exact"] is True
    assert max(s["max_error_relative"].values()) < 1e-8
    # the paper's observations, checkable
    assert s["peak"]["y"] < 1e-20 and s["peak"]["thx"] < 1e-20
    zmin, zmax = s["z_range_m"]
    assert zmax <= 1e-12 and zmin == pytest.approx(s["twice_static_sag_m"], rel=1e-3)
    assert s["peak"]["thy"] > 1e3 * max(s["peak"]["thx"], s["peak"]["thz"])
    assert (out / "displacements.png").exists() and (out / "rotations.png").exists()
    notes = (out / "notes.md").read_text()
    assert "Fig. 5" in notes and "Fig. 6" in notes


def test_exact_resonant_limit_matches_integrator(pump):
    from casadi_model.response import modal_of

    w = float(modal_of(pump).omega_rad_s[4])  # the x mode, driven by the piston force
    pu = pump.with_excitation(speed=w)
    th = time_history(pu, 0.3, 601)
    assert max(th.max_error_relative().values()) < 1e-8
    # secular growth: the envelope keeps rising, t sin(w t)
    x = np.abs(th.exact[:, 0])
    assert x[400:].max() > 1.5 * x[:200].max()

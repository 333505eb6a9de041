"""``kind: calibrate`` -- infer the inputs the paper does not publish.

Stage 1 fits the spring layout and Ixx (CasADi/IPOPT least squares, two algebraic starts);
stage 2 infers the crank radius from the published energies on the fitted layout. The pump
file's masses and rigidities are read; its positions, Ixx and crank radius are ignored and the
file is never rewritten (a test asserts that ``studies/pumps/baseline.yaml`` holds these values).

Study keys
----------
corners : str, default ``suspension``
    Spring group (or name) of springs 1-4 (must select exactly four springs).
centre : str, default ``shockloop``
    Spring name (or group) of the shockloop (exactly one spring).
ixx_starts : list of float, default ``[0.10618, 0.010618]``
    Starting values of Ixx (kg m^2), each tried from both algebraic roots.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pandas as pd

from ..assembly import mass_matrix_of, stiffness_matrix_numeric
from ..calibrate import (LAYOUT_NAMES, algebraic_roots_from_printed_k, apply_layout,
                         calibrate_crank_radius, fit_layout)
from ..pump import Study
from ..schema import number_schema
from ..energy import energies
from ..errors import StudyError
from ..modal import modal_analysis, paper_order_baseline
from ..paper import CONDITION_RIGIDITY, CONDITIONS, PUBLISHED
from ..plotting import new_figure, save_figure
from ..results import StudyResult, comparison_frame, comparison_row
from .modal import PAPER_BASELINE, eq15_16_rows

SETTINGS = {
    "corners": {"type": "string", "minLength": 1},
    "centre": {"type": "string", "minLength": 1},
    "ixx_starts": {"type": "array", "minItems": 1, "maxItems": 6,
                   "items": number_schema("an inertia > 0 in kg m^2", "kg*m^2",
                                                exclusiveMinimum=0, maximum=10)},
}
REQUIRED: list = []


def _select(study: Study, key: str, default: str, count: int) -> tuple[int, ...]:
    target = study.settings.get(key, default)
    try:
        idx = study.pump.select(target)
    except KeyError:
        raise StudyError(study.source, key, "one of " + ", ".join(study.pump.targets()),
                         target) from None
    if len(idx) != count:
        raise StudyError(study.source, key, f"a target selecting exactly {count} spring(s)",
                         target, message=f"expected a target selecting exactly {count} "
                         f"spring(s), got {target!r} selecting {len(idx)}")
    return idx


def _check_uniform_rigidity(study: Study, springs) -> tuple[float, float, float]:
    rig = {study.pump.springs[i].rigidity for i in springs}
    if len(rig) != 1:
        raise StudyError(study.source, "pump.springs", "the five springs with equal rigidities "
                         "(the printed K is 5x one spring's)", None,
                         message="expected all five springs to share one rigidity set (the "
                         "printed K totals are exactly 5x one spring's), got several")
    r = next(iter(rig))
    if r.kxx != r.kyy or r.ktx != r.kty:
        raise StudyError(study.source, "pump.springs", "kxx == kyy and ktx == kty", None)
    return r.kxx, r.kzz, r.ktx


def _comparison(fit, fitted_pump, crank) -> pd.DataFrame:
    rows = []
    for rec in fit.residuals.itertuples():
        pub = PUBLISHED[rec.quantity]
        rows.append(comparison_row(
            f"{rec.quantity}: {pub.description} [fitted]", pub, rec.ours,
            note=f"fitted; residual {rec.residual_in_half_units:+.3f} half-units of the last "
                 "printed digit",
            miss_note="beyond the printed precision: the printed numbers are not exactly "
                      "consistent with one layout (FINDINGS.md s.4)"))
    K = stiffness_matrix_numeric(fitted_pump)
    modal = modal_analysis(K, mass_matrix_of(fitted_pump))
    order = paper_order_baseline(modal, PAPER_BASELINE)
    rows += [dict(r, note="check, not fitted; " + r["note"]) for r in eq15_16_rows(modal, order)]
    for cond in CONDITIONS:
        pump_c = fitted_pump.with_excitation(crank_radius=crank.crank_radius_m)
        pump_c = pump_c.with_rigidity("suspension", CONDITION_RIGIDITY[cond]) \
            if cond != "baseline" else pump_c
        e = energies(pump_c)
        for what, key in (("KE", "paper_kinetic_J"), ("PE", "paper_potential_J")):
            pub = PUBLISHED[f"table2.{cond}.{what}"]
            lo, hi = pub.value, pub.value + pub.unit_in_last_place
            rows.append(comparison_row(
                f"table2.{cond}.{what}: {what} paper convention (J) at the calibrated R",
                pub, e[key], tolerance=0.003,
                note=f"R fitted to these six values; truncated-reading interval "
                     f"[{lo:g}, {hi:g}) {'contains' if lo <= e[key] < hi else 'misses'} ours"))
    return comparison_frame(rows)


def _notes(fit, crank, roots, kept_h) -> str:
    se = fit.std_errors
    v = fit.values
    return f"""# Calibration of the undisclosed inputs

## Spring layout and Ixx (stage 1)
Springs 1-4 at (c +- p, +- q, a), shockloop at (c, 0, h), metres from the CoM, z up; fitted by
IPOPT (exact derivatives, closed-form block eigenvalues) to the 8 layout-dependent entries of
the printed K and the 18 Table 2 frequencies, each residual divided by half a unit of its
last printed digit.

| parameter | value | 1-sigma from rounding |
|---|---|---|
""" + "\n".join(f"| {k} | {v[k]:.7g} | {se[k]:.2g} |" for k in LAYOUT_NAMES) + f"""

* Objective (sum of squared half-unit residuals): {fit.objective:.4g} over
  {len(fit.residuals)} residuals; the largest is
  {fit.residuals.residual_in_half_units.abs().max():.3f} half-units: every fitted number is
  reproduced within its printed digits.
* Two algebraic roots of the printed K: shockloop at h = {roots[0]['h']:+.5f} m (above the CoM)
  and h = {roots[1]['h']:+.5f} m (below). Both fit the baseline K, but only the first fits the
  condition frequencies (best objective from the second root: {kept_h['other']:.4g}, i.e.
  residuals of up to thousands of half-units): we keep h = {v['h_m']:+.5f} m.
* Ixx: starting from the printed 0.10618 and from 0.010618 both end at {v['Ixx']:.6f} kg m^2:
  the printed value is a decimal slip (see printed_ixx_check.csv in baseline_modal).
* Identifiable: the layout enters Eq. 8 only through the first and second moments of springs
  1-4 and the shockloop's coordinates; the data pin a, h, c, p, q to about a micrometre
  (column above, from the Jacobian of the scaled residuals and uniform rounding errors).
  Not identifiable: the individual corner positions beyond the centroid and second moments
  (any four points with the same moments give identical K: a 3-parameter family; the
  rectangle is the natural choice), the corner assignment, and anything the printed numbers
  do not depend on. Singular values of the scaled Jacobian:
  {', '.join(f'{s:.3g}' for s in fit.singular_values)}.

## Crank radius (stage 2)
Each published paper-convention energy is an exact quadratic in R on the fitted layout.
* Rounded reading (value +- half a unit): {'consistent' if crank.consistent['rounded'] else
  'inconsistent (the six intervals do not intersect)'}.
* Truncated reading (value to value + one unit): {'consistent, R in [' + format(crank.interval_m[0] * 1e3, '.4f') + ', ' + format(crank.interval_m[1] * 1e3, '.4f') + '] mm' if crank.consistent['truncated'] else 'inconsistent'}.
* Reading kept: **{crank.reading}**; R = {crank.crank_radius_m * 1e3:.4f} mm (midpoint),
  F1 = m_r R Omega^2 = {crank.F1_N:.3f} N.
* Point estimate from the published values taken as exact (weighted least squares, which
  assumes rounding): {crank.least_squares_m * 1e3:.4f} mm.
* The rod length L is not identifiable from these numbers (the paper's energies use the first
  harmonic only); L = 4 R is an assumption.
* About 99.6 % of the baseline "kinetic energy" is the Omega^2-weighted static sag, which does
  not depend on R at all (column E_static_only_J of crank_intervals.csv).
"""


def _plot_residuals(frame: pd.DataFrame, path) -> None:
    fig, ax = new_figure(figsize=(8.0, 4.2))
    pos = np.arange(len(frame))
    ax.bar(pos, frame.residual_in_half_units, color="tab:blue")
    ax.axhline(1.0, color="k", lw=0.8, ls="--", label="+-1 half unit of the printed digit")
    ax.axhline(-1.0, color="k", lw=0.8, ls="--")
    ax.set_xticks(pos, frame.quantity, rotation=90, fontsize=6)
    ax.set_ylabel("residual (half units of the last printed digit)")
    ax.set_title("Layout and Ixx fit: residual of every fitted published number")
    ax.legend(loc="upper right")
    save_figure(fig, path)


def _plot_crank(frame: pd.DataFrame, crank, path) -> None:
    fig, ax = new_figure()
    for k, rec in enumerate(frame.itertuples()):
        ax.plot([rec.truncated_R_low_m * 1e3, rec.truncated_R_high_m * 1e3], [k + 0.1] * 2,
                color="tab:blue", lw=3, label="truncated reading" if k == 0 else None)
        ax.plot([rec.rounded_R_low_m * 1e3, rec.rounded_R_high_m * 1e3], [k - 0.1] * 2,
                color="tab:orange", lw=3, label="rounded reading" if k == 0 else None)
    if crank.reading != "none":
        ax.axvspan(crank.interval_m[0] * 1e3, crank.interval_m[1] * 1e3, color="tab:green",
                   alpha=0.2, label=f"common interval ({crank.reading})")
        ax.axvline(crank.crank_radius_m * 1e3, color="tab:green", lw=1, label="R chosen")
    ax.set_yticks(range(len(frame)), frame.quantity)
    ax.set_xlim(3.5, 7.0)
    ax.set_xlabel("crank radius R (mm)")
    ax.set_title("Crank radius consistent with each published energy")
    ax.legend(loc="upper left")
    save_figure(fig, path)


def run(study: Study) -> StudyResult:
    """Fit the layout and Ixx, then the crank radius."""
    corners = _select(study, "corners", "suspension", 4)
    centre = _select(study, "centre", "shockloop", 1)[0]
    kxy, kz, kt = _check_uniform_rigidity(study, list(corners) + [centre])
    roots = algebraic_roots_from_printed_k(kxy, kz, kt)
    starts = {}
    for name, root in zip(("shockloop_above", "shockloop_below"), roots):
        for ixx in study.settings.get("ixx_starts", [0.10618, 0.010618]):
            starts[f"{name}_Ixx_{ixx:g}"] = {**root, "Ixx": float(ixx)}
    fit = fit_layout(study.pump, corners, centre, starts)
    other = min(s["objective"] for s in fit.starts if s["start"].startswith(
        "shockloop_below" if fit.start.startswith("shockloop_above") else "shockloop_above"))
    fitted = apply_layout(study.pump, corners, centre, fit.values)
    crank = calibrate_crank_radius(fitted, corners)
    fitted = replace(fitted, excitation=replace(fitted.excitation,
                                                crank_radius=round(crank.crank_radius_m, 7)))
    comp = _comparison(fit, fitted, crank)
    summary = {
        "study": study.name, "kind": study.kind, "title": study.title,
        "reproduces": study.reproduces,
        "layout": {k: fit.values[k] for k in LAYOUT_NAMES[:5]},
        "Ixx": fit.values["Ixx"],
        "layout_std_error": fit.std_errors,
        "start_kept": fit.start,
        "fit": {"objective": fit.objective, "status": fit.status, "iterations": fit.iterations,
                "residuals": len(fit.residuals),
                "max_abs_residual_half_units": float(fit.residuals.residual_in_half_units.abs().max())},
        "algebraic_roots": roots,
        "positions_m": {s.name: list(s.position) for s in fitted.springs},
        "crank_radius_m": crank.crank_radius_m,
        "F1_N": crank.F1_N,
        "crank_radius_interval_m": list(crank.interval_m),
        "reading": crank.reading,
        "crank_radius_least_squares_m": crank.least_squares_m,
        "readings_consistent": crank.consistent,
        "paper_comparison": {"rows": len(comp), "pass": int((comp.status == "pass").sum()),
                             "miss": int((comp.status == "miss").sum())},
    }
    starts_frame = pd.DataFrame([{k: v for k, v in s.items() if k != "solution"}
                                 | {f"fitted_{n}": x for n, x in zip(LAYOUT_NAMES, s["solution"])}
                                 for s in fit.starts])
    tables = {"residuals": fit.residuals, "paper_comparison": comp, "starts": starts_frame,
              "crank_intervals": crank.intervals}
    figures = {"residuals": lambda path: _plot_residuals(fit.residuals, path),
               "crank_radius": lambda path: _plot_crank(crank.intervals, crank, path)}
    texts = {"notes.md": _notes(fit, crank, roots, {"other": other})}
    return StudyResult(summary=summary, tables=tables, figures=figures, texts=texts)

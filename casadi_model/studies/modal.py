"""``kind: modal`` -- natural frequencies, mode shapes, and (with ``reproduces``) the comparison
with the paper's printed K, baseline frequencies and Eqs. 15-16.

Study keys: none beyond the common ones.

Outputs: ``summary.json`` (``natural_frequencies_rad_s``, ``f_Hz``, ``mass_matrix``,
``stiffness_matrix``, ``paper_order``), ``modes.csv``, ``paper_comparison.csv`` (when
``reproduces`` is set), ``printed_ixx_check.csv`` and ``frequencies.png``.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..assembly import DOF, mass_matrix_of, stiffness_matrix_numeric
from ..pump import Study
from ..modal import ModalResult, modal_analysis, paper_order_baseline
from ..paper import DOF_LABELS, PUBLISHED, TABLE2, published
from ..plotting import plot_natural_frequencies
from ..results import StudyResult, comparison_frame, comparison_row

SETTINGS: dict = {}
REQUIRED: list = []

PAPER_BASELINE = [float(TABLE2["baseline"][f"f{i}"]) for i in range(1, 7)]
K_NOTES = {
    "K[x,thz]": "structural zero of the layout (sum of ry over springs is 0)",
}
EQ_MISS = ("The third pair (x 0.043779, theta_y 0.80413) cannot be matched together with the "
           "printed K: K[z,thy] and K[y,thz] imply slightly different shockloop x positions "
           "(FINDINGS.md s.4); a 2e-4 relative inconsistency of the printed matrix.")


def paper_mode_labels(modal: ModalResult, order) -> list[str]:
    """``"f1 (x)"``-style labels for the modes in paper order."""
    dom = modal.dominant_dof
    return [f"f{i + 1} ({dom[j]})" for i, j in enumerate(order)]


def eq15_16_rows(modal: ModalResult, order) -> list[dict]:
    """Comparison rows of the six coefficients of Eqs. 15-16 (overall sign fixed to the paper's)."""
    rows = []
    for n in range(3):
        vec = modal.paper_shapes[:, order[n]]
        paper_thy = published(f"eq16.thy.f{n + 1}").value
        sign = np.sign(paper_thy) * np.sign(vec[4]) or 1.0
        for key, dof in ((f"eq15.x.f{n + 1}", 0), (f"eq16.thy.f{n + 1}", 4)):
            rows.append(comparison_row(
                f"{key}: {'Eq. 15 x' if dof == 0 else 'Eq. 16 theta_y'} coefficient of "
                f"y{n + 1} (unit 2-norm shape of f{n + 1})",
                published(key), sign * vec[dof],
                note="unit 2-norm eigenvector of inv(M)K, sign fixed to the paper's.",
                miss_note=EQ_MISS if n == 2 else "",
            ))
    return rows


def k_rows(K: np.ndarray) -> list[dict]:
    """Comparison rows of every upper-triangle entry of the printed K."""
    rows = []
    for i in range(6):
        for j in range(i, 6):
            key = f"K[{DOF_LABELS[i]},{DOF_LABELS[j]}]"
            pub = PUBLISHED[key]
            note = K_NOTES.get(key, "")
            if pub.value == 0.0 and not note:
                note = "structural zero of Eq. 8 for this layout"
            rows.append(comparison_row(
                f"{key}: stiffness entry (N/m, N/rad, N m/rad)", pub, K[i, j] + 0.0, note=note,
                miss_note="the printed K is not exactly consistent with one layout: the "
                "least-squares layout balances all entries and the 18 frequencies "
                "(FINDINGS.md s.3-4)"))
    return rows


def m_rows(M: np.ndarray) -> list[dict]:
    """Comparison rows of every upper-triangle entry of the printed M (the Ixx typo shows as a
    miss)."""
    rows = []
    for i in range(6):
        for j in range(i, 6):
            key = f"M[{DOF_LABELS[i]},{DOF_LABELS[j]}]"
            rows.append(comparison_row(
                f"{key}: mass-inertia entry ({'kg' if j < 3 else 'kg m^2'})", PUBLISHED[key],
                M[i, j] + 0.0,
                miss_note="printed 0.10618 is a typo for 0.010618: the printed value breaks "
                "the triangle inequality of principal moments and gives y-block frequencies "
                "that match nothing in Table 2 (FINDINGS.md s.2, printed_ixx_check.csv)"
                if (i, j) == (3, 3) else ""))
    return rows


def frequency_rows(modal: ModalResult, order) -> list[dict]:
    """Comparison rows of the six baseline frequencies in the paper's order."""
    rows = []
    for n, j in enumerate(order):
        rows.append(comparison_row(
            f"table2.baseline.f{n + 1}: baseline f{n + 1} (rad/s), our mode {j + 1} "
            f"({modal.dominant_dof[j]})",
            published(f"table2.baseline.f{n + 1}"), modal.omega_rad_s[j],
            note="matched within its block by nearest frequency"))
    return rows


def printed_ixx_check(pump, M: np.ndarray, K: np.ndarray, order) -> pd.DataFrame:
    """What the printed Ixx = 0.10618 would give: y-block frequencies against Table 2's."""
    Mp = M.copy()
    Mp[3, 3] = PUBLISHED["M[thx,thx]"].value
    printed = modal_analysis(K, Mp)
    ours = modal_analysis(K, M)
    rows = []
    ys = sorted((j for j in range(6) if printed.block_of(j) == "y_thx_thz"),
                key=lambda j: printed.omega_rad_s[j])
    yo = sorted((j for j in range(6) if ours.block_of(j) == "y_thx_thz"),
                key=lambda j: ours.omega_rad_s[j])
    paper_y = sorted(PAPER_BASELINE[3:])
    for n in range(3):
        rows.append({"y_block_mode": n + 1, "paper_rad_s": paper_y[n],
                     "with_Ixx_0.010618_rad_s": ours.omega_rad_s[yo[n]],
                     "with_printed_Ixx_0.10618_rad_s": printed.omega_rad_s[ys[n]]})
    return pd.DataFrame(rows)


def modal_notes(study: Study, modal: ModalResult, order, comp: pd.DataFrame) -> str:
    """``notes.md``: what the paper says about the modes and whether ours agrees, with numbers."""
    freqs = modal.omega_rad_s[order]
    dom = [modal.dominant_dof[j] for j in order]
    blocks = [modal.block_of(j) for j in order]
    k_rows_ = comp[comp.quantity.str.startswith("K[")]
    f_rows = comp[comp.quantity.str.startswith("table2.baseline.f")]
    eq_rows = comp[comp.quantity.str.startswith("eq1")]
    lines = [
        f"# {study.title}: notes", "",
        "## frequencies.png -- natural frequencies in the paper's f1..f6 order",
        "- Paper text: six resonance frequencies; the main one 148.44 rad/s (1417 rpm); only "
        "the first three (148.44, 70.14, 78.07 rad/s) matter for x and theta_y, the other three "
        "\"can be neglected because the system response in these frequencies is negligible\".",
        "- Ours: " + ", ".join(f"f{n + 1} = {w:.4f} rad/s ({d})" for n, (w, d) in
                               enumerate(zip(freqs, dom))) + ".",
        f"- Baseline frequencies: {int((f_rows.status == 'pass').sum())} of {len(f_rows)} within "
        f"half a unit of the printed digit (largest difference "
        f"{(f_rows.ours - f_rows.paper).abs().max():.4f} rad/s). Agree.",
        f"- f1..f3 live in the x-z-theta_y block ({', '.join(blocks[:3])}), f4..f6 in the "
        f"y-theta_x-theta_z block ({', '.join(blocks[3:])}). The piston force acts along x with "
        "a moment about y, so it has no component on the second block, which is decoupled from "
        "the first (Ixy = Iyz = 0, layout symmetric in y): f4..f6 are not excited at all, not "
        "merely weakly. Agree, for a stronger reason than the paper gives.",
        f"- Printed K: {int((k_rows_.status == 'pass').sum())} of {len(k_rows_)} entries within "
        "their printed digits with the calibrated layout (studies/calibrate.yaml).",
        f"- Eqs. 15-16: {int((eq_rows.status == 'pass').sum())} of {len(eq_rows)} coefficients "
        "within printed digits; the third pair misses by about 2e-4 relative, an internal "
        "inconsistency of the printed K (FINDINGS.md s.4).",
        "- The printed Ixx = 0.10618 kg m^2 would give the y-block frequencies in "
        "printed_ixx_check.csv, which match nothing in Table 2; 0.010618 reproduces them.",
        "",
    ]
    return "\n".join(lines)


def run(study: Study) -> StudyResult:
    """Modal analysis of the study's pump."""
    pump = study.pump
    K = stiffness_matrix_numeric(pump)
    M = mass_matrix_of(pump)
    modal = modal_analysis(K, M)
    summary = {
        "study": study.name, "kind": study.kind, "title": study.title,
        "reproduces": study.reproduces,
        "natural_frequencies_rad_s": modal.omega_rad_s,
        "natural_frequencies_Hz": modal.f_Hz,
        "dominant_dof": modal.dominant_dof,
        "mass_matrix": M, "stiffness_matrix": K,
        "dof": list(DOF),
    }
    tables = {"modes": modal.to_frame()}
    order = None
    try:
        order = paper_order_baseline(modal, PAPER_BASELINE)
    except ValueError:
        pass  # a pump without the paper's block structure has no f1..f6 labels
    if order is not None:
        summary["paper_order"] = {f"f{n + 1}": {"mode": j + 1, "omega_rad_s": modal.omega_rad_s[j]}
                                  for n, j in enumerate(order)}
    if study.reproduces and order is not None:
        rows = k_rows(K) + frequency_rows(modal, order) + eq15_16_rows(modal, order) + m_rows(M)
        comp = comparison_frame(rows)
        tables["paper_comparison"] = comp
        tables["printed_ixx_check"] = printed_ixx_check(pump, M, K, order)
        summary["paper_comparison"] = {
            "rows": len(comp), "pass": int((comp.status == "pass").sum()),
            "miss": int((comp.status == "miss").sum())}
    texts = {}
    if study.reproduces and order is not None:
        texts["notes.md"] = modal_notes(study, modal, order, comp)
    figures = {}
    if order is not None:
        labels = paper_mode_labels(modal, order)
        freqs = modal.omega_rad_s[order]
        paper = PAPER_BASELINE if study.reproduces else None
        figures["frequencies"] = lambda path: plot_natural_frequencies(
            freqs, labels, paper, path, title=f"{study.title}: natural frequencies")
    return StudyResult(summary=summary, tables=tables, figures=figures, texts=texts)

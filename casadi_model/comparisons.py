"""Paper-comparison rows two study kinds share (Eqs. 15-16 mode shapes, Table 2 energies).

Each function returns rows of :func:`casadi_model.results.comparison_row` built from numbers a
runner computed; the published values come from :mod:`casadi_model.paper`.

Examples
--------
>>> rows = paper_energy_rows({"paper_kinetic_J": 1.0515, "paper_potential_J": 0.0496})
>>> [r["status"] for r in rows]
['pass', 'pass']
"""

from __future__ import annotations

import numpy as np

from .modal import ModalResult
from .paper import published
from .results import comparison_row

ENERGY_TOLERANCE = 0.003
PAPER_ENERGY_NOTE = (
    "paper convention x = K^-1 F_g + (K - Omega^2 M)^-1 F_1 (FINDINGS.md s.5); "
    "tolerance 0.3 % (printed digits read as truncated)"
)
EQ_MISS = (
    "The third pair (x 0.043779, theta_y 0.80413) cannot be matched together with the "
    "printed K: K[z,thy] and K[y,thz] imply slightly different shockloop x positions "
    "(FINDINGS.md s.4); a 2e-4 relative inconsistency of the printed matrix."
)


def eq15_16_rows(modal: ModalResult, order) -> list[dict]:
    """Comparison rows of the six coefficients of Eqs. 15-16 (overall sign fixed to the paper's).

    Parameters
    ----------
    modal : ModalResult
        Our modes.
    order : sequence of int
        Our mode index of the paper's f1..f6 (:func:`casadi_model.modal.paper_order_baseline`).

    Returns
    -------
    list of dict
        Six rows of :func:`casadi_model.results.comparison_row` (x and theta_y of f1..f3).
    """
    rows = []
    for n in range(3):
        vec = modal.paper_shapes[:, order[n]]
        paper_thy = published(f"eq16.thy.f{n + 1}").value
        sign = np.sign(paper_thy) * np.sign(vec[4]) or 1.0
        for key, dof in ((f"eq15.x.f{n + 1}", 0), (f"eq16.thy.f{n + 1}", 4)):
            rows.append(
                comparison_row(
                    f"{key}: {'Eq. 15 x' if dof == 0 else 'Eq. 16 theta_y'} coefficient of "
                    f"y{n + 1} (unit 2-norm shape of f{n + 1})",
                    published(key),
                    sign * vec[dof],
                    note="unit 2-norm eigenvector of inv(M)K, sign fixed to the paper's.",
                    miss_note=EQ_MISS if n == 2 else "",
                )
            )
    return rows


def paper_energy_rows(energy: dict, condition: str = "baseline") -> list[dict]:
    """Comparison rows of Table 2's KE and PE of one condition (paper convention).

    Parameters
    ----------
    energy : dict
        Energy outputs (``paper_kinetic_J``, ``paper_potential_J``...).
    condition : str
        Table 2 column: ``condition1``, ``baseline`` or ``condition2``.

    Returns
    -------
    list of dict
        The KE and PE rows of :func:`casadi_model.results.comparison_row` (J).
    """
    return [
        comparison_row(
            f"table2.{condition}.KE: kinetic energy, paper convention (J)",
            published(f"table2.{condition}.KE"),
            energy["paper_kinetic_J"],
            tolerance=ENERGY_TOLERANCE,
            note=PAPER_ENERGY_NOTE,
        ),
        comparison_row(
            f"table2.{condition}.PE: elastic potential energy, paper convention (J)",
            published(f"table2.{condition}.PE"),
            energy["paper_potential_J"],
            tolerance=ENERGY_TOLERANCE,
            note=PAPER_ENERGY_NOTE,
        ),
    ]

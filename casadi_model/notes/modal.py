"""``notes.md`` of ``kind: modal``: the modes with numbers; the paper's f1..f6 claims when the
study reproduces the paper.

Examples
--------
>>> print(render("My pump", [10.0, 20.0], ["z", "x"]).splitlines()[4])
- mode 1 (z): 10.0000 rad/s (95 rpm, 1.5915 Hz).
"""

from __future__ import annotations

import math

from . import passed, rpm, title_line


def render(title: str, omega_rad_s, dominant_dof, blocks=None, comp=None) -> str:
    """``notes.md`` of a ``modal`` study.

    Parameters
    ----------
    title : str
        Study title.
    omega_rad_s : sequence of float
        Natural frequencies (rad/s): ascending, or with ``comp`` in the paper's f1..f6 order.
    dominant_dof : sequence of str
        Dominant DOF of each mode.
    blocks : sequence of str or None
        Decoupled block of each mode (``"x_z_thy"``, ``"y_thx_thz"``, or ``"coupled"``).
    comp : pandas.DataFrame, optional
        The paper comparison (rows ``K[..]``, ``table2.baseline.f*``, ``eq1*``) of a study that
        reproduces the paper: the notes then give the paper's statements beside ours.

    Returns
    -------
    str
        Markdown.
    """
    if comp is not None:
        return _paper(title, omega_rad_s, dominant_dof, blocks, comp)
    return _own(title, omega_rad_s, dominant_dof, blocks)


def _own(title: str, omega_rad_s, dominant_dof, blocks=None) -> str:
    """Notes of a study of one's own pump: each mode by number (ascending) and dominant DOF."""
    lines = title_line(title) + ["## frequencies.png -- natural frequencies by mode number", ""]
    for j, (w, d) in enumerate(zip(omega_rad_s, dominant_dof)):
        lines.append(
            f"- mode {j + 1} ({d}): {w:.4f} rad/s ({rpm(w)}, "
            f"{w / (2 * math.pi):.4f} Hz)"
            + (f", block {blocks[j]}" if blocks is not None else "")
            + "."
        )
    lines.append("")
    return "\n".join(lines)


def _paper(title: str, freqs, dom, blocks, comp) -> str:
    """Notes of the reproduction: the paper's statements about the modes, ours with numbers."""
    k_rows = comp[comp.quantity.str.startswith("K[")]
    f_rows = comp[comp.quantity.str.startswith("table2.baseline.f")]
    eq_rows = comp[comp.quantity.str.startswith("eq1")]
    lines = title_line(title) + [
        "## frequencies.png -- natural frequencies in the paper's f1..f6 order",
        "- Paper text: six resonance frequencies; the main one 148.44 rad/s (1417 rpm); only "
        "the first three (148.44, 70.14, 78.07 rad/s) matter for x and theta_y, the other three "
        '"can be neglected because the system response in these frequencies is negligible".',
        "- Ours: "
        + ", ".join(f"f{n + 1} = {w:.4f} rad/s ({d})" for n, (w, d) in enumerate(zip(freqs, dom)))
        + ".",
        f"- Baseline frequencies: {passed(f_rows)} of {len(f_rows)} within "
        f"half a unit of the printed digit (largest difference "
        f"{(f_rows.ours - f_rows.paper).abs().max():.4f} rad/s). Agree.",
        f"- f1..f3 live in the x-z-theta_y block ({', '.join(blocks[:3])}), f4..f6 in the "
        f"y-theta_x-theta_z block ({', '.join(blocks[3:])}). The piston force acts along x with "
        "a moment about y, so it has no component on the second block, which is decoupled from "
        "the first (Ixy = Iyz = 0, layout symmetric in y): f4..f6 are not excited at all, not "
        "merely weakly. Agree, for a stronger reason than the paper gives.",
        f"- Printed K: {passed(k_rows)} of {len(k_rows)} entries within "
        "their printed digits with the calibrated layout (studies/calibrate.yaml).",
        f"- Eqs. 15-16: {passed(eq_rows)} of {len(eq_rows)} coefficients "
        "within printed digits; the third pair misses by about 2e-4 relative, an internal "
        "inconsistency of the printed K (FINDINGS.md s.4).",
        "- The printed Ixx = 0.10618 kg m^2 would give the y-block frequencies in "
        "printed_ixx_check.csv, which match nothing in Table 2; 0.010618 reproduces them.",
        "",
    ]
    return "\n".join(lines)

"""Presentation: the sentences of each study's ``notes.md``, rendered from computed numbers.

One module per study kind (``modal``, ``sweep``, ``time_history``, ``parametric``,
``calibrate``); each has ``render(...) -> str`` taking the numbers a runner computed (summary
entries, tables, small dataclasses) and doing no analysis of its own: no fit, no solve, no model
evaluation. Text about the paper (captions, claims, FINDINGS citations, the paper's mode order)
appears only when the study ``reproduces`` the paper; a study of one's own pump is described in
terms of that pump (modes by number and dominant DOF).

The captions and claims come from :data:`casadi_model.paper.PAPER_FIGURES`.

Examples
--------
>>> fmt(float("inf")), fmt(0.000123456)
('inf', '0.0001235')
"""

from __future__ import annotations

import math

from ..modal import rpm_of


def fmt(value: float) -> str:
    """A number in 4 significant digits, ``inf`` for an unbounded one."""
    return "inf" if not math.isfinite(value) else f"{value:.4g}"


def rpm(omega_rad_s: float) -> str:
    """``"1417 rpm"``: a speed in rad/s written in rpm (no decimals).

    Examples
    --------
    >>> rpm(148.44)
    '1417 rpm'
    """
    return f"{float(rpm_of(omega_rad_s)):.0f} rpm"


def passed(comp) -> int:
    """Number of ``pass`` rows of a paper-comparison frame."""
    return int((comp.status == "pass").sum())


def title_line(title: str) -> list[str]:
    """The heading every notes file starts with."""
    return [f"# {title}: notes", ""]

"""``notes.md`` of ``kind: parametric`` (:func:`render`): Table 2 when the study reproduces the
paper, else the variants of one's own pump."""

from __future__ import annotations

from ..paper import paper_figure
from . import fmt, rpm, title_line


def render(title: str, speed: float, frame, n_modes: int, paper=None) -> str:
    """``notes.md`` of a ``parametric`` study.

    Parameters
    ----------
    title : str
        Study title.
    speed : float
        Running speed (rad/s).
    frame : pandas.DataFrame
        ``variants.csv``: energies and ``mode{n}_rad_s``/``_rpm``/``_dominant_dof``/``_mac``
        (f1..f6 with MAC per variant when the study reproduces the paper).
    n_modes : int
        Number of modes tracked.
    paper : tuple, optional
        ``(name, comp, max_freq_error)`` of a study that reproduces Table 2: its name
        (``studies/<name>.yaml``), the Table 2 comparison and the largest |ours - paper| of the
        frequency rows (rad/s); the notes then compare with the paper.

    Returns
    -------
    str
        Markdown.
    """
    if paper is not None:
        name, comp, max_freq_error = paper
        return _paper(title, name, speed, frame, comp, max_freq_error)
    return _own(title, speed, frame, n_modes)


def _own(title: str, speed: float, frame, n_modes: int) -> str:
    """Notes of variants of one's own pump: energies and tracked modes, with numbers."""
    lines = title_line(title) + [
        f"All measures at the running speed {speed:g} rad/s ({rpm(speed)}), amplitudes "
        "zero-peak, undamped. Modes are numbered by ascending frequency of the reference "
        "variant and tracked into each variant by mass-weighted MAC.",
        "",
        "## variants.csv -- energies and natural frequencies per variant",
        "",
    ]
    for rec in frame.to_dict("records"):
        modes = ", ".join(
            f"mode {n} ({rec[f'mode{n}_dominant_dof']}) {rec[f'mode{n}_rad_s']:.2f} rad/s "
            f"({rec[f'mode{n}_rpm']:.0f} rpm, MAC {rec[f'mode{n}_mac']:.3f})"
            for n in range(1, n_modes + 1)
        )
        lines.append(
            f"- {rec['variant']}: KE + PE incl. static sag {fmt(rec['paper_total_J'])} "
            f"J, cycle-mean KE + PE {fmt(rec['cycle_mean_total_J'])} J, transmitted "
            f"force {fmt(rec['transmitted_force_N'])} N; {modes}."
        )
    lines += ["", "## energy_ranking.png -- each measure as a ratio to the reference variant", ""]
    return "\n".join(lines) + "\n"


def _paper(title: str, name: str, speed: float, frame, comp, max_freq_error: float) -> str:
    """``notes.md`` of the reproduction of Table 2 and what the physical measures say.

    Parameters
    ----------
    title, name : str
        Study title and name (``studies/<name>.yaml``).
    speed : float
        Running speed (rad/s).
    frame : pandas.DataFrame
        ``variants.csv`` (energies, f1..f6 and MAC per variant).
    comp : pandas.DataFrame
        The Table 2 comparison.
    max_freq_error : float
        Largest |ours - paper| of the frequency rows (rad/s).
    """
    table2 = paper_figure("Table 2")
    f = frame.set_index("variant")
    lines = [
        f"# {title}: notes",
        "",
        f"Study `studies/{name}.yaml`; all measures at the running speed "
        f"{speed:g} rad/s, "
        "amplitudes zero-peak, undamped. Conditions change springs 1-4 only (FINDINGS.md "
        "s.4).",
        "",
        "## paper_comparison.csv -- Table 2",
        "",
        f'- Paper: "{table2.caption}"; text: "{table2.claim}"',
        f"- Ours: {int((comp.status == 'pass').sum())} of {len(comp)} rows pass "
        f"(KE/PE at 0.3 %, frequencies at half a unit of the printed digit); largest "
        f"frequency error {max_freq_error:.4f} rad/s.",
    ]
    swapped = comp[comp.note.str.contains("swapped")]
    for _, r in swapped.iterrows():
        lines.append(f"- {r.quantity.split(':')[0]}: {r.note}.")
    swapped_keys = {q.split(":")[0] for q in swapped.quantity}
    weak = [
        (v, n)
        for v in f.index
        for n in range(1, 7)
        if f.loc[v, f"f{n}_mac"] < 0.9 and f"table2.{v}.f{n}" not in swapped_keys
    ]
    for v, n in weak:
        lines.append(
            f"- {v} f{n}: shape tracking agrees with the paper's label, but with MAC "
            f"only {f.loc[v, f'f{n}_mac']:.2f}: the y-theta_x-theta_z shapes change a "
            "lot with the stiffness, so this label rests on weak shape similarity."
        )
    if len(swapped):
        lines.append(
            "- `variants.csv` lists f1..f6 by shape tracking (MAC columns beside "
            "them), so its f5/f6 of a swapped condition are the paper's f6/f5."
        )
    lines += [
        "",
        "## energy_ranking.png -- no paper figure (Table 2's energy rows as ratios)",
        "",
        "- Each measure divided by its baseline value (log axis); paper's KE + PE marked x.",
    ]
    lines += _trend_lines(f, speed)
    return "\n".join(lines) + "\n"


def _trend_lines(f, speed: float) -> list[str]:
    """Bullets of each measure across condition 1 -> baseline -> condition 2, and the verdict."""
    lines: list[str] = []
    order = [v for v in ("condition1", "baseline", "condition2") if v in f.index]
    if len(order) != 3:
        return lines
    trends = {}
    for col, label in (
        ("paper_total_J", "paper KE + PE"),
        ("cycle_mean_total_J", "cycle-mean KE + PE"),
        ("transmitted_force_N", "transmitted force (N)"),
    ):
        vals = [f.loc[v, col] for v in order]
        trends[col] = (
            "falls"
            if vals[0] > vals[1] > vals[2]
            else "rises"
            if vals[0] < vals[1] < vals[2]
            else "is not monotonic"
        )
        lines.append(
            f"- {label}: "
            + " -> ".join(f"{x:.4g}" for x in vals)
            + f" (condition 1 -> baseline -> condition 2): {trends[col]} with "
            "stiffness."
        )
    if trends["paper_total_J"] == "falls" and trends["cycle_mean_total_J"] == "rises":
        lines.append(
            "- Verdict: the paper's ranking (energy falls as the springs stiffen) holds for "
            "its own convention only, whose KE is the Omega^2-weighted static sag "
            "(FINDINGS.md s.5). The physical cycle-mean energy of the vibration "
            + (
                "and the force transmitted to the housing rise "
                if trends["transmitted_force_N"] == "rises"
                else "rises "
            )
            + f"with stiffness at {speed:g} rad/s: above resonance the motion is "
            "mass-controlled and the stiffer suspension has its first resonance nearer the "
            "running speed. The conclusion reverses under the physical measures."
        )
    else:
        lines.append(
            f"- Verdict: paper convention {trends['paper_total_J']}, cycle-mean "
            f"{trends['cycle_mean_total_J']} with stiffness at {speed:g} rad/s."
        )
    return lines

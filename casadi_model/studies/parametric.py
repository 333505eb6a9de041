"""``kind: parametric`` -- energies and natural frequencies of pump variants (the paper's
Table 2).

Study keys: ``variants`` (required), a list of ``{name, target, rigidity, position}``; a
variant with only a ``name`` is the pump as it is (and is the reference for mode tracking; the
first variant if none is bare).

For each variant: the energies of every convention at the running speed (the CasADi
``energy_function``; amplitudes zero-peak), the natural frequencies, and their labels f1..f6 in
the paper's order, tracked from the reference by mass-weighted MAC
(:func:`casadi_model.modal.paper_order`). Variants named like Table 2's columns
(``condition1``, ``baseline``, ``condition2``) are compared with the paper: KE and PE at 0.3 %
(FINDINGS.md s.5), frequencies at half a unit of the printed digit. Where the MAC-tracked mode
misses a printed frequency and the other mode of the same block hits it, the row compares with
that mode and its note says the paper's labels are swapped relative to mode shape (MAC values
given).

Outputs: ``paper_comparison.csv``, ``variants.csv`` (one row per variant: every energy
measure, f1..f6 in the paper's order and their MAC), ``energy_ranking.png``, ``notes.md``,
``summary.json``.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..schema import VARIANTS_SCHEMA

from ..pump import Study
from ..energy import ENERGY_OUTPUTS, energies
from ..modal import ModalResult, mac, paper_order, paper_order_baseline
from ..paper import TABLE2, published
from ..plotting import plot_energy_ranking
from ..response import modal_of
from ..results import StudyResult, comparison_frame, comparison_row
from .response import paper_energy_rows
from .sweep import variant_pumps
from .sweep import check  # noqa: F401  (same run-time checks: the variants)

SETTINGS = {"variants": VARIANTS_SCHEMA}
REQUIRED = ["variants"]
PAPER_BASELINE = [float(TABLE2["baseline"][f"f{i}"]) for i in range(1, 7)]
BLOCKS = ((0, 1, 2), (3, 4, 5))


def reference_index(study: Study) -> int:
    """Index of the first variant with only a ``name`` (the unmodified pump), else 0."""
    for i, v in enumerate(study.settings["variants"]):
        if set(v) == {"name"}:
            return i
    return 0


def frequency_rows(name: str, modal: ModalResult, order, mac_values, reference: ModalResult,
                   ref_order) -> list[dict]:
    """Table 2 rows f1..f6 of one condition, with the swap check within each block."""
    rows = []
    for n in range(6):
        key = f"table2.{name}.f{n + 1}"
        pub = published(key)
        j = order[n]
        row = comparison_row(f"{key}: f{n + 1} (rad/s), our mode {j + 1} "
                             f"({modal.dominant_dof[j]}), MAC {mac_values[n]:.3f}", pub,
                             modal.omega_rad_s[j], note="tracked from the baseline by "
                             "mass-weighted MAC")
        if row["status"] == "miss":
            block = next(b for b in BLOCKS if n in b)
            for m in block:
                k = order[m]
                if k == j:
                    continue
                alt = comparison_row(row["quantity"], pub, modal.omega_rad_s[k])
                if alt["status"] == "pass":
                    shape = mac(reference.shapes[:, [ref_order[n]]], modal.shapes[:, [k]],
                                reference.mass_matrix)[0, 0]
                    row = comparison_row(
                        f"{key}: f{n + 1} (rad/s), our mode {k + 1} ({modal.dominant_dof[k]})",
                        pub, modal.omega_rad_s[k],
                        note=(f"the paper's labels are swapped relative to mode shape: the "
                              f"printed f{n + 1} is our mode {k + 1} (MAC {shape:.3f} with the "
                              f"baseline f{n + 1} shape), while shape tracking labels our mode "
                              f"{j + 1} ({modal.omega_rad_s[j]:.2f} rad/s, MAC "
                              f"{mac_values[n]:.3f}) as f{n + 1} and this one as "
                              f"f{m + 1} (FINDINGS.md s.4: f5/f6 can swap)"))
                    break
        rows.append(row)
    return rows


def variant_row(name: str, energy: dict, modal: ModalResult, order, mac_values) -> dict:
    """One row of ``variants.csv``."""
    row = {"variant": name, **{k: energy[k] for k in ENERGY_OUTPUTS}}
    for n, j in enumerate(order):
        row[f"f{n + 1}_rad_s"] = modal.omega_rad_s[j]
        row[f"f{n + 1}_dominant_dof"] = modal.dominant_dof[j]
        row[f"f{n + 1}_mac"] = mac_values[n]
    return row


def run(study: Study) -> StudyResult:
    """Energies and labelled frequencies of every variant, against Table 2 where named so."""
    pumps = variant_pumps(study)
    ref = modal_of(pumps[reference_index(study)][1])
    ref_order = paper_order_baseline(ref, PAPER_BASELINE)
    rows, table, per_variant = [], [], {}
    for name, pump in pumps:
        energy = energies(pump)
        modal = modal_of(pump)
        order, mac_values = paper_order(modal, ref, ref_order)
        table.append(variant_row(name, energy, modal, order, mac_values))
        per_variant[name] = {
            "energy": {k: energy[k] for k in ENERGY_OUTPUTS},
            "frequencies_rad_s": {f"f{n + 1}": modal.omega_rad_s[j] for n, j in enumerate(order)},
            "mac": {f"f{n + 1}": mac_values[n] for n in range(6)},
        }
        if name in TABLE2:
            rows += paper_energy_rows(energy, name)
            rows += frequency_rows(name, modal, order, mac_values, ref, ref_order)
    comp = comparison_frame(rows)
    frame = pd.DataFrame(table)
    summary = {
        "study": study.name, "kind": study.kind, "title": study.title,
        "reproduces": study.reproduces, "speed_rad_s": study.pump.excitation.speed,
        "variants": per_variant,
        "paper_comparison": {"rows": len(comp), "pass": int((comp.status == "pass").sum()),
                             "miss": int((comp.status == "miss").sum())},
    }
    tables = {"paper_comparison": comp, "variants": frame}
    figures = {"energy_ranking": lambda path: plot_energy_ranking(
        list(frame.variant), {
            "paper KE + PE": frame.paper_total_J, "cycle-mean KE + PE": frame.cycle_mean_total_J,
            "transmitted force": frame.transmitted_force_N},
        path, f"{study.title}: energy measures at {study.pump.excitation.speed:g} rad/s",
        paper=[float(TABLE2[v]["KE"]) + float(TABLE2[v]["PE"]) if v in TABLE2 else None
               for v in frame.variant])}
    texts = {"notes.md": notes(study, frame, comp)}
    return StudyResult(summary=summary, tables=tables, figures=figures, texts=texts)


def notes(study: Study, frame: pd.DataFrame, comp: pd.DataFrame) -> str:
    """``notes.md``: the Table 2 comparison and what the physical measures say."""
    speed = study.pump.excitation.speed
    f = frame.set_index("variant")
    lines = [f"# {study.title}: notes", "",
             f"Study `studies/{study.name}.yaml`; all measures at the running speed "
             f"{speed:g} rad/s, "
             "amplitudes zero-peak, undamped. Conditions change springs 1-4 only (FINDINGS.md "
             "s.4).", "",
             "## paper_comparison.csv -- Table 2", "",
             "- Paper: \"Table 2: Results from computational simulation of spring stiffness "
             "variation\"; text: \"An increase in the spring stiffness leads to an increase of "
             "the resonance frequency and to a decrease of the overall kinetic and potential "
             "energies.\"",
             f"- Ours: {int((comp.status == 'pass').sum())} of {len(comp)} rows pass "
             f"(KE/PE at 0.3 %, frequencies at half a unit of the printed digit); largest "
             f"frequency error {_max_abs_freq_error(comp):.4f} rad/s."]
    swapped = comp[comp.note.str.contains("swapped")]
    for _, r in swapped.iterrows():
        lines.append(f"- {r.quantity.split(':')[0]}: {r.note}.")
    swapped_keys = {q.split(":")[0] for q in swapped.quantity}
    weak = [(v, n) for v in f.index for n in range(1, 7) if f.loc[v, f"f{n}_mac"] < 0.9
            and f"table2.{v}.f{n}" not in swapped_keys]
    for v, n in weak:
        lines.append(f"- {v} f{n}: shape tracking agrees with the paper's label, but with MAC "
                     f"only {f.loc[v, f'f{n}_mac']:.2f}: the y-theta_x-theta_z shapes change a "
                     "lot with the stiffness, so this label rests on weak shape similarity.")
    if len(swapped):
        lines.append("- `variants.csv` lists f1..f6 by shape tracking (MAC columns beside "
                     "them), so its f5/f6 of a swapped condition are the paper's f6/f5.")
    lines += ["", "## energy_ranking.png -- no paper figure (Table 2's energy rows as ratios)",
              "", "- Each measure divided by its baseline value (log axis); paper's KE + PE "
              "marked x."]
    order = [v for v in ("condition1", "baseline", "condition2") if v in f.index]
    if len(order) == 3:
        trends = {}
        for col, label in (("paper_total_J", "paper KE + PE"),
                           ("cycle_mean_total_J", "cycle-mean KE + PE"),
                           ("transmitted_force_N", "transmitted force (N)")):
            vals = [f.loc[v, col] for v in order]
            trends[col] = ("falls" if vals[0] > vals[1] > vals[2] else
                           "rises" if vals[0] < vals[1] < vals[2] else "is not monotonic")
            lines.append(f"- {label}: " + " -> ".join(f"{x:.4g}" for x in vals)
                         + f" (condition 1 -> baseline -> condition 2): {trends[col]} with "
                         "stiffness.")
        if trends["paper_total_J"] == "falls" and trends["cycle_mean_total_J"] == "rises":
            lines.append(
                "- Verdict: the paper's ranking (energy falls as the springs stiffen) holds for "
                "its own convention only, whose KE is the Omega^2-weighted static sag "
                "(FINDINGS.md s.5). The physical cycle-mean energy of the vibration "
                + ("and the force transmitted to the housing rise "
                   if trends["transmitted_force_N"] == "rises" else "rises ")
                + f"with stiffness at {speed:g} rad/s: above resonance the motion is "
                "mass-controlled and the stiffer suspension has its first resonance nearer the "
                "running speed. The conclusion reverses under the physical measures.")
        else:
            lines.append(f"- Verdict: paper convention {trends['paper_total_J']}, cycle-mean "
                         f"{trends['cycle_mean_total_J']} with stiffness at {speed:g} rad/s.")
    return "\n".join(lines) + "\n"


def _max_abs_freq_error(comp: pd.DataFrame) -> float:
    freq = comp[comp.quantity.str.contains(r"\.f\d:", regex=True)]
    return float(np.max(np.abs(freq.ours - freq.paper))) if len(freq) else float("nan")

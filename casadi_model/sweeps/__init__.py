"""Frequency sweeps: the steady-state response over many speeds, vectorised.

For each speed Omega of the grid, the same quantities as :mod:`casadi_model.response` (SI units,
zero-peak amplitudes): the first-harmonic amplitudes of x and theta_y (the paper's Figs. 7-8),
the energies of every convention (:data:`~casadi_model.energy.ENERGY_OUTPUTS`) and the force and
moment transmitted to the housing.

Evaluation is by **modal superposition of the same model**: M, K and the speed-dependent force
vectors come from the model's CasADi Functions (the forces through a mapped Function of
``(p, Omega)``); then, with mass-normalised shapes ``Phi`` and natural frequencies ``omega_j``,

``X_h(Omega) = Phi diag(1 / (omega_j^2 - (h Omega)^2 + 2 i zeta omega_j h Omega)) Phi^T F_h(Omega)``

which is exactly ``(K - (h Omega)^2 M + i h Omega C)^-1 F_h`` for modal damping ``C``
(:func:`~casadi_model.response.modal_damping_matrix`). Modes the force does not drive
(``|phi_j^T F| <= 1e-9 max_k |phi_k^T F|``, the y-theta_x-theta_z block here) contribute exactly
zero and are dropped, so their frequencies are not singular. :func:`casadi_sweep` evaluates the
CasADi response Function mapped over the speeds; tests and the sweep study cross-check the two
(the study on a sample: spread speeds and every resonance neighbourhood).

The kernel works on constants computed once per pump (:func:`modal_constants`): the modal
forces ``phi_j^T F_h(Omega) = a_j + Omega^2 b_j`` (the crank force scales with ``Omega^2``; the
form is checked against the CasADi Function at spread speeds, and the forces are mapped through
it at every speed when it does not hold), the rows ``x``, ``theta_y`` of ``Phi`` and ``K Phi``,
``C Phi`` for the transmitted force and moment, and the static displacement in modal
coordinates ``s = Phi^T M x_s``. Per speed only the driven modal coordinates ``q_j`` are
formed; with ``Phi^T M Phi = I`` and ``Phi^T K Phi = diag(omega_j^2)`` the energies are
diagonal quadratic forms (``x^T M x = sum (s_j + Re q_j)^2``, ``X^H K X = sum omega_j^2
|q_j|^2``). Speeds go through in cache-sized blocks (:data:`CHUNK`); :func:`streamed_sweep`
streams a whole study grid (:func:`speed_grid_chunks`) in bounded memory.

A speed where ``h Omega`` is within 1e-9 (relative) of a driven natural frequency is a
*resonance*: undamped, its amplitudes and energies are unbounded and reported as ``inf``
(never divided by zero). :func:`speed_grid` adds refinement points on both sides of every
resonance, down to 1e-6 relative distance, and the resonance itself, so peaks do not depend on
the grid.

Examples
--------
>>> grid, centre = speed_grid(0.0, 10.0, 11, [5.0], points_per_side=2)
>>> grid.size, int(centre.sum()), float(grid[centre][0])
(15, 1, 5.0)
"""

from __future__ import annotations

from .forces import CHUNK, DRIVEN_REL, driven_modes, force_of_speed, resonance_speeds
from .grid import crosscheck_sample, refinement_points, speed_grid, speed_grid_chunks
from .kernel import ModalConstants, modal_constants, modal_sweep, sweep_chunks
from .loaded import loaded_modal_sweep
from .reference import casadi_sweep, worst_relative_difference
from .result import NUMERIC_COLUMNS, SWEEP_COLUMNS, SweepResult
from .streamed import StreamedSweep, streamed_sweep

__all__ = [
    "CHUNK",
    "DRIVEN_REL",
    "NUMERIC_COLUMNS",
    "SWEEP_COLUMNS",
    "ModalConstants",
    "StreamedSweep",
    "SweepResult",
    "casadi_sweep",
    "crosscheck_sample",
    "driven_modes",
    "force_of_speed",
    "loaded_modal_sweep",
    "modal_constants",
    "modal_sweep",
    "refinement_points",
    "resonance_speeds",
    "speed_grid",
    "speed_grid_chunks",
    "streamed_sweep",
    "sweep_chunks",
    "worst_relative_difference",
]

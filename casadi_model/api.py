"""The functions a script or notebook calls on a pump or a study (re-exported by the package).

Each is a thin layer over the module that does the work: :mod:`casadi_model.loader` reads and
validates files, :mod:`casadi_model.studies` runs a study, :mod:`casadi_model.response` and
:mod:`casadi_model.sweeps` evaluate the model's CasADi Functions. Nothing here writes a file.

Examples
--------
>>> import casadi_model as cm
>>> pump = cm.load_pump("studies/pumps/baseline.yaml")
>>> cm.modal_analysis(pump).omega_rad_s.round(2).tolist()[:2]
[70.14, 75.97]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .lazy import lazy_module
from .pump import Pump, Study

pd = lazy_module("pandas")


def load_pump(path) -> Pump:
    """Read and validate a pump file (YAML; SI units, or quantities with units where allowed).

    Parameters
    ----------
    path : str or path-like
        The pump file (``studies/pumps/baseline.yaml`` is the paper's pump).

    Returns
    -------
    Pump

    Raises
    ------
    CasadiModelError
        A one-line ``FILE: key.path: expected X, got Y`` on a bad file or a pump that is not
        physical (not held in all six DOF, ...).

    Examples
    --------
    >>> import casadi_model as cm
    >>> pump = cm.load_pump("studies/pumps/baseline.yaml")
    >>> len(pump.springs), pump.mass.m
    (5, 6.159)
    """
    from .loader import load_pump as _load_pump

    return _load_pump(path)


def load_study(path) -> Study:
    """Read and validate a study file and the pump it names.

    Parameters
    ----------
    path : str or path-like
        The study file (``studies/*.yaml``).

    Returns
    -------
    Study

    Raises
    ------
    CasadiModelError
        A one-line error naming the file and key on a bad file.

    Examples
    --------
    >>> import casadi_model as cm
    >>> study = cm.load_study("studies/sweep_baseline.yaml")
    >>> study.kind, study.settings["speeds"]["count"]
    ('sweep', 2001)
    """
    from .loader import load_study as _load_study

    return _load_study(path)


def run(study):
    """Run a study (a :class:`~casadi_model.pump.Study` or the path of a study file).

    Nothing is written; ``result.save(folder)`` writes the results folder the command line
    would (``casadi-model run`` does exactly this, atomically).

    Parameters
    ----------
    study : Study or str or path-like
        A loaded study, or a YAML study file (loaded and validated first).

    Returns
    -------
    StudyResult
        ``exit_status`` 3 when a solver failed (the result still holds its log).

    Examples
    --------
    >>> import casadi_model as cm
    >>> result = cm.run("studies/baseline_modal.yaml")
    >>> result.to_pandas("modes")["omega_rad_s"].round(2).tolist()[:3]
    [70.14, 75.97, 78.07]
    """
    from .studies import run_study

    if not isinstance(study, Study):
        study = load_study(study)
    return run_study(study)


def modal_analysis(pump: Pump):
    """Natural frequencies and mode shapes of a pump (M and K from the model's Functions).

    Parameters
    ----------
    pump : Pump
        As :func:`~casadi_model.loader.load_pump` returns it.

    Returns
    -------
    ModalResult
        ``omega_rad_s`` ascending, mass-normalised ``shapes``; ``to_frame()`` one row per mode.

    Examples
    --------
    >>> import casadi_model as cm
    >>> modes = cm.modal_analysis(cm.load_pump("studies/pumps/baseline.yaml"))
    >>> modes.to_frame()[["mode", "dominant_dof"]].head(3).values.tolist()
    [[1, 'thy'], [2, 'thz'], [3, 'z']]
    """
    from .response import modal_of

    return modal_of(pump)


def steady_state(pump: Pump, speed=None, damping_ratio: float = 0.0):
    """Steady-state response of a pump at one crank speed.

    Parameters
    ----------
    pump : Pump
        The pump (its ``excitation`` gives the force).
    speed : float, optional
        Crank speed Omega (rad/s); default the pump's ``excitation.speed``.
    damping_ratio : float
        Modal damping ratio of every mode (0: undamped, as in the paper).

    Returns
    -------
    SteadyState
        Static sag, complex amplitudes per harmonic, energies; ``to_frame()`` in SI units.

    Raises
    ------
    ModelError
        Undamped, at a speed that puts a harmonic on a natural frequency.

    Examples
    --------
    >>> import numpy as np, casadi_model as cm
    >>> pump = cm.load_pump("studies/pumps/baseline.yaml")
    >>> r = cm.steady_state(pump, speed=3450 * 2 * np.pi / 60)
    >>> round(r.speed_rad_s, 3), r.to_frame()["harmonic"].tolist()
    (361.283, [0, 1])
    """
    from .response import steady_state as _steady_state

    return _steady_state(pump, speed, damping_ratio)


@dataclass(frozen=True)
class SweepSet:
    """The sweeps of one or more variants of a pump over the same speeds.

    Parameters
    ----------
    sweeps : tuple of SweepResult
        One per variant, in the order given.

    Examples
    --------
    >>> import casadi_model as cm
    >>> pump = cm.load_pump("studies/pumps/baseline.yaml")
    >>> s = cm.sweep(pump, {"start_rad_s": 10, "stop_rad_s": 400, "count": 5})
    >>> s.names, s.to_frame().shape[0]
    (['pump'], 5)
    """

    sweeps: tuple

    @property
    def names(self) -> list[str]:
        """The variant names."""
        return [s.variant for s in self.sweeps]

    def __getitem__(self, name: str):
        """The :class:`~casadi_model.sweeps.SweepResult` of the variant ``name``."""
        for s in self.sweeps:
            if s.variant == name:
                return s
        raise KeyError(name)

    def __iter__(self):
        return iter(self.sweeps)

    def __len__(self) -> int:
        return len(self.sweeps)

    def to_frame(self) -> pd.DataFrame:
        """Every variant's rows in one frame (column ``variant`` tells them apart).

        Returns
        -------
        pandas.DataFrame
        """
        return pd.concat([s.to_frame() for s in self.sweeps], ignore_index=True)


def speeds_from(speeds) -> np.ndarray:
    """Speeds (rad/s) from an array or a ``{start_rad_s, stop_rad_s, count}`` mapping.

    Parameters
    ----------
    speeds : array_like or mapping
        Speeds in rad/s, or a uniform grid as a study's ``speeds:`` key gives it.

    Returns
    -------
    numpy.ndarray

    Examples
    --------
    >>> speeds_from({"start_rad_s": 0, "stop_rad_s": 10, "count": 3}).tolist()
    [0.0, 5.0, 10.0]
    """
    if isinstance(speeds, dict):
        unknown = set(speeds) - {"start_rad_s", "stop_rad_s", "count"}
        if unknown:
            raise ValueError(
                f"speeds: unknown keys {sorted(unknown)}; expected start_rad_s, stop_rad_s, count"
            )
        return np.linspace(
            float(speeds["start_rad_s"]), float(speeds["stop_rad_s"]), int(speeds["count"])
        )
    return np.asarray(speeds, dtype=float).ravel()


def sweep(pump: Pump, speeds, variants=None, damping_ratio: float = 0.0) -> SweepSet:
    """Sweep a pump (and variants of it) over crank speeds.

    Parameters
    ----------
    pump : Pump
        The pump the variants change.
    speeds : array_like or mapping
        Speeds in rad/s, or ``{"start_rad_s": ..., "stop_rad_s": ..., "count": ...}`` (a uniform
        grid; the sweep *study* also refines around resonances, this function does not).
    variants : list of mapping, optional
        As a study's ``variants:``: ``{name, target, rigidity, position}`` each (only ``name``:
        the pump as it is). Default: the pump itself, named ``"pump"``.
    damping_ratio : float
        Modal damping ratio of every mode (0: undamped; resonances are then ``inf``).

    Returns
    -------
    SweepSet
        One :class:`~casadi_model.sweeps.SweepResult` per variant; ``to_frame()`` all rows.

    Examples
    --------
    >>> import casadi_model as cm
    >>> pump = cm.load_pump("studies/pumps/baseline.yaml")
    >>> s = cm.sweep(pump, [100.0, 200.0], variants=[
    ...     {"name": "baseline"},
    ...     {"name": "soft", "target": "suspension", "rigidity": {"kzz": 3700}}])
    >>> s.to_frame().groupby("variant").size().to_dict()
    {'baseline': 2, 'soft': 2}
    """
    from .sweeps import modal_sweep
    from .variants import apply_variant

    grid = speeds_from(speeds)
    variants = variants or [{"name": "pump"}]
    out = []
    for i, variant in enumerate(variants):
        changed = apply_variant(pump, dict(variant), pump.source, f"variants[{i}]")
        out.append(modal_sweep(changed, grid, damping_ratio, str(variant.get("name", i))))
    return SweepSet(tuple(out))

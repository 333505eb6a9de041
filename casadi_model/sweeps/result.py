"""What a sweep gives: :class:`SweepResult`, one variant's rows over its speeds."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..energy import ENERGY_OUTPUTS
from ..lazy import lazy_module
from ..modal import ModalResult
from .forces import resonance_speeds

pd = lazy_module("pandas")

SWEEP_COLUMNS = ("variant", "omega_rad_s", "x_amp_m", "thy_amp_rad", *ENERGY_OUTPUTS, "resonance")
NUMERIC_COLUMNS = ("x_amp_m", "thy_amp_rad", *ENERGY_OUTPUTS)


@dataclass(frozen=True)
class SweepResult:
    """One variant's sweep (SI units; amplitudes zero-peak).

    Attributes
    ----------
    variant : str
    omega_rad_s : (n,) speeds
    values : dict of column name -> (n,) array, for :data:`NUMERIC_COLUMNS`; ``inf`` at undamped
        resonances
    resonance : (n,) bool
    modal : ModalResult of the variant
    driven : (6,) bool, modes the force drives
    driven_by_harmonic : tuple of (6,) bool
        The modes each solved harmonic drives, when extra loads make them differ (else empty).
    damping_ratio : float

    Examples
    --------
    >>> from casadi_model.loader import load_pump
    >>> from casadi_model.sweeps import modal_sweep
    >>> s = modal_sweep(load_pump("studies/pumps/baseline.yaml"), [100.0, 200.0], 0.02, "base")
    >>> s.to_frame()[["variant", "omega_rad_s"]].values.tolist()
    [['base', 100.0], ['base', 200.0]]
    """

    variant: str
    omega_rad_s: np.ndarray
    values: dict
    resonance: np.ndarray
    modal: ModalResult
    driven: np.ndarray
    damping_ratio: float = 0.0
    driven_by_harmonic: tuple = ()  # (6,) bool per solved harmonic, when loads make them differ

    def resonances(self, harmonics) -> list[tuple[float, int, int]]:
        """``(speed, mode, h)`` of every resonance: the modes each harmonic drives.

        Parameters
        ----------
        harmonics : sequence of int
            The solved harmonics.

        Returns
        -------
        list of (float, int, int)
            ``(speed, mode, h)``, sorted by speed (rad/s).
        """
        if not self.driven_by_harmonic:
            return resonance_speeds(self.modal, self.driven, harmonics)
        return sorted(
            (float(self.modal.omega_rad_s[j] / h), j, h)
            for h, on in zip(harmonics, self.driven_by_harmonic)
            for j in np.flatnonzero(on)
        )

    def __getitem__(self, column: str) -> np.ndarray:
        return self.values[column]

    def to_frame(self) -> pd.DataFrame:
        """Columns :data:`SWEEP_COLUMNS` (``resonance`` as 0/1).

        Returns
        -------
        pandas.DataFrame
        """
        data = {"variant": self.variant, "omega_rad_s": self.omega_rad_s}
        data.update({k: self.values[k] for k in NUMERIC_COLUMNS})
        data["resonance"] = self.resonance.astype(int)
        return pd.DataFrame(data, columns=list(SWEEP_COLUMNS))

    def peak_speeds(self, column: str = "x_amp_m") -> np.ndarray:
        """Speeds of the local maxima of a column over finite values (rad/s).

        Parameters
        ----------
        column : str
            One of :data:`NUMERIC_COLUMNS`.

        Returns
        -------
        numpy.ndarray
            Speeds (rad/s).
        """
        v = np.where(np.isfinite(self.values[column]), self.values[column], np.inf)
        inner = (v[1:-1] > v[:-2]) & (v[1:-1] >= v[2:])
        return self.omega_rad_s[1:-1][inner]

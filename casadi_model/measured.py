"""Measured modal data read and checked: ``modes.csv`` of a tap test (kind ``update``).

``modes.csv`` has the columns ``mode`` (a label, an integer), ``f_Hz`` (> 0), optionally
``damping_ratio`` and ``sd_Hz`` (> 0, the standard deviation of the measured frequency), then
one column per sensor name: the measured mode shape at that sensor, any scale and sign, a blank
cell where it was not measured. Every problem is one :class:`~casadi_model.errors.StudyError`
naming the study file, ``measured.modes`` and the column or row.

Examples
--------
>>> import io
>>> m = read_modes(io.StringIO("mode,f_Hz,a,b\\n1,8.0,1.0,\\n"), ["a", "b"], "s.yaml")
>>> m.f_Hz.tolist(), m.shapes.tolist()[0][0], bool(np.isnan(m.shapes[1, 0]))
([8.0], 1.0, True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import StudyError
from .lazy import lazy_module

pd = lazy_module("pandas")

OPTIONAL_COLUMNS = ("damping_ratio", "sd_Hz")
KEY = "measured.modes"


@dataclass(frozen=True)
class MeasuredModes:
    """Measured natural frequencies and shapes at the sensors.

    Attributes
    ----------
    labels : (k,) int array, the ``mode`` column
    f_Hz : (k,) measured frequencies (Hz)
    sd_Hz : (k,) standard deviations (Hz), NaN where not given
    damping_ratio : (k,) NaN where not given
    sensors : tuple of str, every sensor of the study, in its order
    shapes : (n_sensors, k) measured shapes, NaN where not measured (or no column)
    """

    labels: np.ndarray
    f_Hz: np.ndarray
    sd_Hz: np.ndarray
    damping_ratio: np.ndarray
    sensors: tuple
    shapes: np.ndarray

    @property
    def has_sd(self) -> bool:
        """Whether every mode has its ``sd_Hz``."""
        return bool(np.all(np.isfinite(self.sd_Hz)))

    def subset(self, keep) -> MeasuredModes:
        """The modes at the positions ``keep``."""
        keep = list(keep)
        return MeasuredModes(
            self.labels[keep],
            self.f_Hz[keep],
            self.sd_Hz[keep],
            self.damping_ratio[keep],
            self.sensors,
            self.shapes[:, keep],
        )


def _exists(path, key: str, file) -> None:
    """Refuse a measured-data path that is not a file (file-like objects pass)."""
    from pathlib import Path

    if isinstance(path, (str, Path)) and not Path(path).is_file():
        raise StudyError(file, key, "an existing file (relative to the study file)", str(path))


def _numeric(frame, column: str, file, key: str = KEY) -> np.ndarray:
    values = pd.to_numeric(frame[column], errors="coerce").to_numpy(dtype=float)
    bad = np.flatnonzero(np.isnan(values) & frame[column].notna().to_numpy())
    if bad.size:
        raise StudyError(
            file,
            f"{key}: column {column!r}, row {int(bad[0]) + 1}",
            "a number",
            str(frame[column].iloc[bad[0]]),
        )
    return values


def _required(frame, file) -> None:
    for column in ("mode", "f_Hz"):
        if column not in frame.columns:
            raise StudyError(
                file,
                KEY,
                "",
                None,
                message=f"missing column {column!r} (columns: mode, f_Hz, "
                "[damping_ratio], [sd_Hz], then one per sensor)",
            )


def read_modes(path, sensor_names, file) -> MeasuredModes:
    """Read and check a measured ``modes.csv``.

    Parameters
    ----------
    path : path-like or file-like
    sensor_names : sequence of str
        The study's ``sensors`` names (every shape column must be one).
    file : path-like
        The study file, named in errors.

    Returns
    -------
    MeasuredModes

    Raises
    ------
    StudyError
        A missing column, a shape column not in ``sensors``, a non-numeric cell, a frequency
        or ``sd_Hz`` not positive, a repeated mode label, or no sensor column at all.
    """
    _exists(path, KEY, file)
    try:
        frame = pd.read_csv(path, keep_default_na=False, na_values=[""], dtype=str)
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise StudyError(file, KEY, "a readable CSV file", str(path), message=str(exc)) from None
    frame.columns = [str(c).strip() for c in frame.columns]
    _required(frame, file)
    shape_cols = [c for c in frame.columns if c not in ("mode", "f_Hz", *OPTIONAL_COLUMNS)]
    unknown = [c for c in shape_cols if c not in sensor_names]
    if unknown:
        raise StudyError(
            file,
            f"{KEY}: column {unknown[0]!r}",
            "",
            None,
            message=f"sensor {unknown[0]!r} is not in sensors ({', '.join(sensor_names)})",
        )
    if not shape_cols:
        raise StudyError(file, KEY, "", None, message="no sensor column (mode shapes)")
    values = {c: _numeric(frame, c, file) for c in frame.columns}
    for column in ("mode", "f_Hz"):
        missing = np.flatnonzero(np.isnan(values[column]))
        if missing.size:
            raise StudyError(file, f"{KEY}: column {column!r}, row {int(missing[0]) + 1}",
                             "a number", None)  # fmt: skip
    for column in ("f_Hz", "sd_Hz"):
        v = values.get(column)
        if v is not None and np.any(v[np.isfinite(v)] <= 0):
            row = int(np.flatnonzero(np.isfinite(v) & (v <= 0))[0])
            raise StudyError(file, f"{KEY}: column {column!r}, row {row + 1}",
                             "a frequency > 0 (Hz)", float(v[row]))  # fmt: skip
    labels = values["mode"].astype(int)
    if len(set(labels)) != labels.size:
        raise StudyError(file, f"{KEY}: column 'mode'", "unique mode labels", labels.tolist())
    n = labels.size
    nan = np.full(n, np.nan)
    order = list(sensor_names)  # a sensor without a column: not measured in any mode
    return MeasuredModes(
        labels,
        values["f_Hz"],
        values.get("sd_Hz", nan),
        values.get("damping_ratio", nan),
        tuple(order),
        np.array([values.get(s, nan) for s in order]),
    )


def modes_frame(labels, f_Hz, shapes, sensors, sd_Hz=None, damping_ratio=None) -> pd.DataFrame:
    """A ``modes.csv`` table (the format :func:`read_modes` reads), shapes (n_sensors, k).

    Parameters
    ----------
    labels : sequence of int
        Mode numbers.
    f_Hz : sequence of float
        Natural frequencies (Hz), one per mode.
    shapes : array_like, shape (n_sensors, k)
        Mode shapes at the sensors, one column per mode.
    sensors : sequence of str
        Sensor names, one per row of ``shapes`` (the shape columns).
    sd_Hz : sequence of float, optional
        Standard deviation of each frequency (Hz), column ``sd_Hz``.
    damping_ratio : sequence of float, optional
        Damping ratio of each mode (-), column ``damping_ratio``.

    Returns
    -------
    pandas.DataFrame
        Columns ``mode, f_Hz[, damping_ratio][, sd_Hz]`` then one per sensor.

    Examples
    --------
    >>> modes_frame([1], [8.0], np.array([[1.0]]), ["a"], sd_Hz=[0.02]).columns.tolist()
    ['mode', 'f_Hz', 'sd_Hz', 'a']
    """
    frame = pd.DataFrame({"mode": np.asarray(labels, dtype=int), "f_Hz": f_Hz})
    if damping_ratio is not None:
        frame["damping_ratio"] = damping_ratio
    if sd_Hz is not None:
        frame["sd_Hz"] = sd_Hz
    for i, name in enumerate(sensors):
        frame[name] = np.asarray(shapes)[i]
    return frame


FRF_KEY = "measured.frf"
FRF_REQUIRED = ("f_Hz", "input", "sensor", "re", "im")


def read_frf(path, sensor_names, input_names, file) -> pd.DataFrame:
    """Measured FRFs: a UFF file of type-58 records (by ``pyuff``) or a CSV with the columns
    ``f_Hz, input, sensor, re, im`` (the ``frf.csv`` of ``kind: frf``), checked.

    Parameters
    ----------
    path : str or os.PathLike
        The file: ``.uff`` / ``.unv`` (type-58 records) or CSV.
    sensor_names, input_names : sequence of str
        The names the study lists; every FRF row must use them.
    file : str
        The study file, named in an error.

    Returns
    -------
    pandas.DataFrame
        Columns ``f_Hz`` (Hz), ``input``, ``sensor``, ``re``, ``im`` (the FRF's real and imaginary
        parts, in the quantity's SI unit per N).

    Raises
    ------
    StudyError
        No type-58 record, a missing column, a non-numeric cell, a frequency not positive, or
        a sensor or input name the study does not list.
    """
    from .frf import read_uff

    _exists(path, FRF_KEY, file)
    path_s = str(path)
    if path_s.lower().endswith((".uff", ".unv")):
        frame = read_uff(path, file)
    else:
        try:
            frame = pd.read_csv(path, keep_default_na=False, na_values=[""])
        except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
            raise StudyError(file, FRF_KEY, "a readable CSV or UFF file", path_s,
                             message=str(exc)) from None  # fmt: skip
        for column in FRF_REQUIRED:
            if column not in frame.columns:
                raise StudyError(file, FRF_KEY, "", None,
                                 message=f"missing column {column!r} (columns: "
                                 + ", ".join(FRF_REQUIRED) + ")")  # fmt: skip
        for column in ("f_Hz", "re", "im"):
            frame[column] = _numeric(frame, column, file, FRF_KEY)
    for column, names in (("sensor", sensor_names), ("input", input_names)):
        unknown = sorted(set(frame[column].astype(str)) - set(names))
        if unknown:
            raise StudyError(file, f"{FRF_KEY}: {column} {unknown[0]!r}", "", None,
                             message=f"{column} {unknown[0]!r} is not in "
                             f"{column}s ({', '.join(names) or 'none given'})")  # fmt: skip
    if np.any(frame["f_Hz"].to_numpy(float) <= 0):
        raise StudyError(file, f"{FRF_KEY}: column 'f_Hz'", "frequencies > 0 (Hz)",
                         float(frame["f_Hz"].min()))  # fmt: skip
    return frame

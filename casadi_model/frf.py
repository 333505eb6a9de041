"""Frequency response functions (FRFs) of the pump on its springs: the virtual tap test.

For unit impacts ``B`` (6 x n_inputs, :func:`casadi_model.sensors.input_matrix`) and sensors
``S`` (n_sensors x 6, :func:`casadi_model.sensors.sensor_matrix`), at circular frequency ``w``:

* receptance ``H(w) = S (K - w^2 M + i (w C + H_s))^-1 B`` (m/N);
* mobility ``i w H`` ((m/s)/N); accelerance ``-w^2 H`` ((m/s^2)/N, the test-lab default);

with ``C`` the viscous damping (modal: ``C = M Phi diag(2 zeta_j omega_j) Phi^T M``, or the
springs' own ``cxx..ctz``) and ``H_s`` the springs' hysteretic damping ``sum eta_i K_i``.
The complex solve is the real system ``[[A, -D], [D, A]] [X_re; X_im] = [B; 0]`` with
``A = K - w^2 M``, ``D = w C + H_s``: one CasADi Function of ``(p, C, H_s, S, B, w)`` calling
the ``stiffness_matrix`` and ``mass_matrix`` Functions of the
:func:`~casadi_model.assembly.model_for` model, solved by LAPACK QR, mapped over the frequency lines (:func:`frf_lines`). With modal damping
(``damping_ratio``), where ``C`` is diagonal in the modes, the same FRFs are the exact
superposition of the six modes (no truncation), one SX Function of the numeric modes
(:func:`modal_frf_function`) and about ten times faster; ``tests/test_frf.py`` checks both
against a direct numpy solve. It is exact (no modal truncation: six DOF, six modes);
an undamped FRF is infinite at a natural frequency, so a damping is required.

UFF type 58 (the test-lab exchange format) is written and read with ``pyuff``
(:func:`write_uff`, :func:`read_uff`); each record names its sensor and input in ``id1``/``id2``
(``"sensor a1x"``, ``"input h1"``) so a file read back gives the same long table.

Examples
--------
>>> from pathlib import Path
>>> from casadi_model.loader import load_pump
>>> from casadi_model.sensors import Sensor
>>> pump = load_pump(Path(__file__).parents[1] / "studies" / "pumps" / "baseline.yaml")
>>> s = [Sensor("z", (0.0, 0.0, 0.0), (0.0, 0.0, 1.0))]
>>> H = frf_lines(pump, s, s, [1.0], damping_ratio=0.02, quantity="receptance")
>>> bool(abs(H[0, 0, 0].real * 37450 - 1) < 0.01)  # ~ 1/Kzz well below resonance
True
"""

from __future__ import annotations

import functools

import casadi as ca
import numpy as np

from .assembly import model_for, parameter_vector
from .errors import StudyError
from .kinds.frf import QUANTITIES
from .lazy import lazy_module
from .modal import eigenmodes
from .sensors import input_matrix, sensor_matrix

pd = lazy_module("pandas")

UNITS = {"accelerance": "(m/s^2)/N", "mobility": "(m/s)/N", "receptance": "m/N"}
FRF_COLUMNS = ("f_Hz", "input", "sensor", "re", "im", "magnitude", "phase_rad")


def complex_solve_expr(A, D, B, solver: str = "lapackqr"):
    """``(X_re, X_im)`` of ``(A + i D) X = B`` for real ``A, D`` (n x n), ``B`` (n x k), MX:
    the real ``2n`` system solved by ``solver`` (a CasADi linear solver, differentiable).

    Parameters
    ----------
    A, D : casadi.MX, shape (n, n)
        Real and imaginary parts of the system matrix.
    B : casadi.MX, shape (n, k)
        The (real) right-hand sides.
    solver : str
        A CasADi linear solver plugin (``ca.solve``'s third argument).

    Returns
    -------
    X_re, X_im : casadi.MX, shape (n, k)
        Real and imaginary parts of the solution.
    """
    n, k = A.shape[0], B.shape[1]
    big = ca.vertcat(ca.horzcat(A, -D), ca.horzcat(D, A))
    sol = ca.solve(big, ca.vertcat(B, ca.MX.zeros(n, k)), solver)
    return sol[0:n, :], sol[n : 2 * n, :]


def quantity_factor(quantity: str, w):
    """``(re, im)`` of the factor turning receptance into ``quantity`` at ``w`` (SX or float).

    Parameters
    ----------
    quantity : {"accelerance", "mobility", "receptance"}
        The FRF quantity wanted.
    w : float or casadi.SX or casadi.MX
        The circular frequency (rad/s).

    Returns
    -------
    re, im
        The factor's real and imaginary parts (``-w^2``, ``i w`` or 1).

    Raises
    ------
    ValueError
        An unknown ``quantity``.

    Examples
    --------
    >>> quantity_factor("accelerance", 2.0), quantity_factor("mobility", 2.0)
    ((-4.0, 0), (0, 2.0))
    """
    if quantity == "receptance":
        return 1, 0
    if quantity == "mobility":
        return 0, w
    if quantity == "accelerance":
        return -(w**2), 0
    raise ValueError(f"quantity {quantity!r}: one of {', '.join(QUANTITIES)}")


@functools.lru_cache(maxsize=32)
def frf_function(key, n_sensors: int, n_inputs: int, quantity: str) -> ca.Function:
    """``(p, C, H, S, B, w) -> (H_re, H_im)``: the FRF matrix (n_sensors x n_inputs) at ``w``.

    ``key`` is :func:`~casadi_model.assembly.model_key` of the pump (its model's structure).

    Parameters
    ----------
    key : hashable
        The model key of the pump.
    n_sensors, n_inputs : int
        Rows of ``S`` and columns of ``B``.
    quantity : {"accelerance", "mobility", "receptance"}
        The FRF quantity (its unit in :data:`UNITS`).

    Returns
    -------
    casadi.Function
        Inputs ``p``, ``C`` (6x6, viscous damping, N s/m), ``H`` (6x6, hysteretic damping, N/m),
        ``S`` (n_sensors x 6), ``B`` (6 x n_inputs), ``w`` (rad/s); outputs ``H_re``, ``H_im``
        (n_sensors x n_inputs).
    """
    from .assembly import model_for

    model = model_for(key)
    p = ca.MX.sym("p", model.p.shape[0])
    C, Hs = ca.MX.sym("C", 6, 6), ca.MX.sym("H", 6, 6)
    S, B = ca.MX.sym("S", n_sensors, 6), ca.MX.sym("B", 6, n_inputs)
    w = ca.MX.sym("w")
    K, M = model.function("stiffness_matrix")(p), model.function("mass_matrix")(p)
    xr, xi = complex_solve_expr(K - w**2 * M, w * C + Hs, B)
    fr, fi = quantity_factor(quantity, w)
    yr, yi = S @ xr, S @ xi
    return ca.Function(
        "frf",
        [p, C, Hs, S, B, w],
        [fr * yr - fi * yi, fr * yi + fi * yr],
        ["p", "C", "H", "S", "B", "w"],
        ["H_re", "H_im"],
    )


@functools.lru_cache(maxsize=32)
def modal_frf_function(n_lines: int, n_pairs: int, quantity: str) -> ca.Function:
    """``(omega, zeta, R, w) -> (H_re, H_im)``, each (n_lines x n_pairs): the FRFs at the
    lines ``w`` (rad/s, a column) by modal superposition,
    ``H = sum_r R_r / (omega_r^2 - w^2 + 2 i zeta_r omega_r w)`` over all six modes (exact for
    modal damping: no truncation); ``R`` (6 x n_pairs) holds each mode's residues
    ``(S phi_r)_i (phi_r^T B)_j``. MX with whole-vector operations (one node per operation,
    not per line), the lines times the residues one matrix product.

    Parameters
    ----------
    n_lines : int
        Number of frequency lines.
    n_pairs : int
        Number of sensor-input pairs (columns of ``R``).
    quantity : {"accelerance", "mobility", "receptance"}
        The FRF quantity (its unit in :data:`UNITS`).

    Returns
    -------
    casadi.Function
        Inputs ``omega`` (6, rad/s), ``zeta`` (6, -), ``R`` (6 x n_pairs), ``w`` (n_lines,
        rad/s); outputs ``H_re``, ``H_im`` (n_lines x n_pairs).

    Raises
    ------
    ValueError
        An unknown ``quantity``.
    """
    omega, zeta = ca.MX.sym("omega", 6), ca.MX.sym("zeta", 6)
    R, w = ca.MX.sym("R", 6, n_pairs), ca.MX.sym("w", n_lines)
    g_re, g_im = [], []
    for r in range(6):
        a, b = omega[r] ** 2 - w**2, 2 * zeta[r] * omega[r] * w
        den = a**2 + b**2
        g_re.append(a / den)
        g_im.append(-b / den)
    re, im = ca.horzcat(*g_re) @ R, ca.horzcat(*g_im) @ R
    if quantity == "accelerance":
        fr = -(w**2)
        re, im = fr * re, fr * im
    elif quantity == "mobility":
        re, im = -w * im, w * re
    elif quantity != "receptance":
        raise ValueError(f"quantity {quantity!r}: one of {', '.join(QUANTITIES)}")
    return ca.Function("modal_frf", [omega, zeta, R, w], [re, im],
                       ["omega", "zeta", "R", "w"], ["H_re", "H_im"])  # fmt: skip


def damping_matrices(pump, damping_ratio=None) -> tuple[np.ndarray, np.ndarray]:
    """``(C, H_s)`` of a pump: modal damping from ``damping_ratio`` (one value or one per
    mode, ascending), else the springs' own viscous and hysteretic damping.

    Parameters
    ----------
    pump : casadi_model.pump.Pump
        The pump.
    damping_ratio : float or sequence of 6 float, optional
        Modal damping ratio(s) (-); ``None`` takes the springs' own damping.

    Returns
    -------
    C : numpy.ndarray, shape (6, 6)
        Viscous damping matrix at the CoM (N s/m, N m s/rad blocks).
    H_s : numpy.ndarray, shape (6, 6)
        Hysteretic damping matrix (stiffness units; zeros with modal damping).

    Raises
    ------
    ValueError
        Neither a damping ratio nor any spring damping (the FRF would be infinite at the
        natural frequencies), or a damping-ratio list not of six values.
    """
    model = model_for(pump)
    p = parameter_vector(pump)
    if damping_ratio is None:
        H, C = (np.asarray(m) for m in model.function("damping_matrices")(p))
        if not (np.any(H) or np.any(C)):
            raise ValueError(
                "no damping: give damping_ratio (modal) or spring damping (an undamped FRF "
                "is infinite at the natural frequencies)"
            )
        return C, H
    zeta = np.broadcast_to(np.asarray(damping_ratio, dtype=float), (6,))
    modal = eigenmodes(model.evaluate("stiffness_matrix", p), model.evaluate("mass_matrix", p))
    M, phi = modal.mass_matrix, modal.shapes
    C = M @ phi @ np.diag(2.0 * zeta * modal.omega_rad_s) @ phi.T @ M
    return C, np.zeros((6, 6))


def frf_lines(
    pump, sensors, inputs, f_Hz, damping_ratio=None, quantity: str = "accelerance"
) -> np.ndarray:
    """The FRFs at the frequency lines ``f_Hz``: complex array (n_f, n_sensors, n_inputs).

    Parameters
    ----------
    pump : casadi_model.pump.Pump
    sensors, inputs : sequence of casadi_model.sensors.Sensor
    f_Hz : (n_f,) array_like
        Frequency lines (Hz, > 0).
    damping_ratio : float or sequence of 6, optional
        Modal damping; without it the springs' own damping (see :func:`damping_matrices`).
    quantity : {"accelerance", "mobility", "receptance"}

    Returns
    -------
    numpy.ndarray
        ``H[k, i, j]``: sensor i, input j, line k, in the unit of ``quantity`` (:data:`UNITS`).
    """
    from .assembly import model_key

    f = np.atleast_1d(np.asarray(f_Hz, dtype=float))
    S, B = sensor_matrix(sensors), input_matrix(inputs)
    ns, ni = len(sensors), len(inputs)
    w = 2 * np.pi * f[None, :]
    if damping_ratio is not None:  # modal damping: superposition of the six modes (exact)
        model, p = model_for(pump), parameter_vector(pump)
        modal = eigenmodes(model.evaluate("stiffness_matrix", p), model.evaluate("mass_matrix", p))
        zeta = np.broadcast_to(np.asarray(damping_ratio, dtype=float), (6,))
        SPhi, PhiB = S @ modal.shapes, modal.shapes.T @ B
        R = np.einsum("ir,rj->rji", SPhi, PhiB).reshape(6, ni * ns)  # pair index j ns + i
        fun = modal_frf_function(f.size, ns * ni, quantity)
        re, im = (np.asarray(v) for v in fun(modal.omega_rad_s, zeta, R, w.ravel()))
        H = (re + 1j * im).reshape(f.size, ni, ns).transpose(0, 2, 1)
        return H
    else:
        C, Hs = damping_matrices(pump, damping_ratio)
        fun = frf_function(model_key(pump), ns, ni, quantity).map(f.size, "serial")
        re, im = fun(parameter_vector(pump), C, Hs, S, B, w)
    # the map stacks the (ns x ni) blocks side by side: (ns, ni * n_f), column-major blocks
    re = np.asarray(re).reshape(ns, f.size, ni).transpose(1, 0, 2)
    im = np.asarray(im).reshape(ns, f.size, ni).transpose(1, 0, 2)
    return re + 1j * im


def frequency_lines(spec: dict, file, key: str = "frequencies") -> np.ndarray:
    """Lines (Hz) from ``{start_Hz | start_rad_s, stop_Hz | stop_rad_s, count}`` (SI).

    Parameters
    ----------
    spec : dict
        ``start_Hz`` or ``start_rad_s``, ``stop_Hz`` or ``stop_rad_s``, and ``count`` (SI numbers).
    file : str or os.PathLike
        The study file, named in an error.
    key : str
        The study key of ``spec``, named in an error.

    Returns
    -------
    numpy.ndarray
        ``count`` evenly spaced lines (Hz) from start to stop.

    Raises
    ------
    StudyError
        Both or neither of a bound's units, a start <= 0 or a stop <= start.

    Examples
    --------
    >>> frequency_lines({"start_Hz": 1.0, "stop_Hz": 3.0, "count": 3}, "s.yaml").tolist()
    [1.0, 2.0, 3.0]
    """

    def bound(which):
        hz, rad = f"{which}_Hz", f"{which}_rad_s"
        if (hz in spec) == (rad in spec):
            raise StudyError(file, f"{key}.{which}_Hz", f"exactly one of {hz} or {rad}", None)
        return float(spec[hz]) if hz in spec else float(spec[rad]) / (2 * np.pi)

    start, stop = bound("start"), bound("stop")
    if not start > 0:
        raise StudyError(file, f"{key}.start", "a frequency > 0", start)
    if not stop > start:
        raise StudyError(file, f"{key}.stop", f"a frequency above start ({start:g} Hz)", stop)
    return np.linspace(start, stop, int(spec["count"]))


def frf_frame(f_Hz, H: np.ndarray, sensors, inputs) -> pd.DataFrame:
    """The long table of ``frf.csv``: one row per line, input and sensor (:data:`FRF_COLUMNS`),
    ordered by input, then sensor, then frequency.

    Parameters
    ----------
    f_Hz : (n_f,) array_like
        Frequency lines (Hz).
    H : numpy.ndarray of complex, shape (n_f, n_sensors, n_inputs)
        The FRFs (:func:`frf_lines`).
    sensors, inputs : sequence of casadi_model.sensors.Sensor
        The sensors and inputs of ``H``'s axes 1 and 2.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`FRF_COLUMNS` (``magnitude`` in the quantity's unit, ``phase_rad`` in rad).
    """
    f = np.asarray(f_Hz, dtype=float)
    ns, ni = len(sensors), len(inputs)
    block = H.transpose(2, 1, 0).reshape(-1)  # input, sensor, line
    return pd.DataFrame(
        {
            "f_Hz": np.tile(f, ns * ni),
            "input": np.repeat([s.name for s in inputs], ns * f.size),
            "sensor": np.tile(np.repeat([s.name for s in sensors], f.size), ni),
            "re": block.real,
            "im": block.imag,
            "magnitude": np.abs(block),
            "phase_rad": np.angle(block),
        }
    )


def frf_array(frame: pd.DataFrame, sensors, inputs) -> tuple[np.ndarray, np.ndarray]:
    """``(f_Hz, H)`` back from a long table (:func:`frf_frame` layout; the columns ``f_Hz,
    input, sensor, re, im``): ``H`` (n_f, n_sensors, n_inputs), NaN where a pair is missing.

    Parameters
    ----------
    frame : pandas.DataFrame
        The long table.
    sensors, inputs : sequence of str
        Sensor and input names, in the order wanted on ``H``'s axes 1 and 2.

    Returns
    -------
    f_Hz : numpy.ndarray
        The distinct frequency lines (Hz), increasing.
    H : numpy.ndarray of complex, shape (n_f, n_sensors, n_inputs)
        The FRFs.
    """
    f = np.unique(frame["f_Hz"].to_numpy(dtype=float))
    H = np.full((f.size, len(sensors), len(inputs)), np.nan + 0j)
    si = {n: i for i, n in enumerate(sensors)}
    ii = {n: i for i, n in enumerate(inputs)}
    k = np.searchsorted(f, frame["f_Hz"].to_numpy(dtype=float))
    rows = frame["sensor"].map(si).to_numpy()
    cols = frame["input"].map(ii).to_numpy()
    H[k, rows, cols] = frame["re"].to_numpy(float) + 1j * frame["im"].to_numpy(float)
    return f, H


# --------------------------------------------------------------------------- UFF 58 (pyuff)

AXIS_CODES = {(1, 0, 0): 1, (0, 1, 0): 2, (0, 0, 1): 3, (-1, 0, 0): -1, (0, -1, 0): -2}
AXIS_CODES[(0, 0, -1)] = -3


def axis_code(direction) -> int:
    """UFF direction code of a unit vector: +-1..3 along an axis, 0 (scalar) otherwise.

    Parameters
    ----------
    direction : 3-vector of float
        A unit direction.

    Returns
    -------
    int
        ``1, 2, 3`` (x, y, z; negative for the reverse direction) or 0.

    Examples
    --------
    >>> axis_code((0.0, -1.0, 0.0)), axis_code((0.6, 0.8, 0.0))
    (-2, 0)
    """
    key = tuple(int(round(v)) for v in direction)
    exact = np.allclose(direction, key, atol=1e-9)
    return AXIS_CODES.get(key, 0) if exact else 0


def uff_records(f_Hz, H, sensors, inputs, quantity: str) -> list[dict]:
    """Type-58 records (pyuff ``prepare_58`` dictionaries), one per sensor-input pair.

    Parameters
    ----------
    f_Hz : (n_f,) array_like
        Frequency lines (Hz).
    H : numpy.ndarray of complex, shape (n_f, n_sensors, n_inputs)
        The FRFs.
    sensors, inputs : sequence of casadi_model.sensors.Sensor
        The sensors and inputs of ``H``'s axes 1 and 2.
    quantity : {"accelerance", "mobility", "receptance"}
        The FRF quantity, written in ``id3`` with its unit.

    Returns
    -------
    list of dict
        One record per input and sensor (input-major).
    """
    import pyuff

    f = np.asarray(f_Hz, dtype=float)
    even = f.size > 1 and bool(np.allclose(np.diff(f), f[1] - f[0], rtol=1e-9, atol=0))
    records = []
    for j, inp in enumerate(inputs):
        for i, sen in enumerate(sensors):
            records.append(
                pyuff.prepare_58(
                    binary=0,
                    id1=f"sensor {sen.name}",
                    id2=f"input {inp.name}",
                    id3=f"{quantity} {UNITS[quantity]}",
                    func_type=4,
                    rsp_node=i + 1,
                    rsp_dir=axis_code(sen.direction),
                    ref_node=j + 1,
                    ref_dir=axis_code(inp.direction),
                    data=np.ascontiguousarray(H[:, i, j]),
                    x=f,
                    abscissa_spacing=int(even),
                    abscissa_spec_data_type=18,
                    ordinate_spec_data_type=12,
                    orddenom_spec_data_type=13,
                )
            )
    return records


def write_uff(path, f_Hz, H, sensors, inputs, quantity: str) -> None:
    """Write the FRFs as a UFF file of type-58 records (ASCII) with ``pyuff``.

    Parameters
    ----------
    path : str or os.PathLike
        The file written (overwritten).
    f_Hz : (n_f,) array_like
        Frequency lines (Hz).
    H : numpy.ndarray of complex, shape (n_f, n_sensors, n_inputs)
        The FRFs.
    sensors, inputs : sequence of casadi_model.sensors.Sensor
        The sensors and inputs of ``H``'s axes 1 and 2.
    quantity : {"accelerance", "mobility", "receptance"}
        The FRF quantity.
    """
    import pyuff

    pyuff.UFF(str(path)).write_sets(
        uff_records(f_Hz, H, sensors, inputs, quantity), mode="overwrite"
    )


def read_uff(path, file=None) -> pd.DataFrame:
    """The type-58 records of a UFF file as the long FRF table (``f_Hz, input, sensor, re,
    im``). A record's sensor and input are the names in ``id1``/``id2`` when written by
    :func:`write_uff`, else ``<node><dir>`` of its response and reference.

    Parameters
    ----------
    path : str or os.PathLike
        The UFF file.
    file : str or os.PathLike, optional
        The study file named in an error (default ``path``).

    Returns
    -------
    pandas.DataFrame
        Columns ``f_Hz`` (Hz), ``input``, ``sensor``, ``re``, ``im``.

    Raises
    ------
    StudyError
        The file holds no type-58 record.
    """
    import pyuff

    uff = pyuff.UFF(str(path))
    types = list(uff.get_set_types())
    idx = [k for k, t in enumerate(types) if int(t) == 58]
    if not idx:
        raise StudyError(
            file or path, "measured.frf", "a UFF file with type-58 (FRF) records", str(path)
        )
    parts = []
    for k in idx:
        rec = uff.read_sets(k)
        sensor = _uff_name(rec.get("id1", ""), "sensor", rec["rsp_node"], rec["rsp_dir"])
        inp = _uff_name(rec.get("id2", ""), "input", rec["ref_node"], rec["ref_dir"])
        data = np.asarray(rec["data"])
        parts.append(
            pd.DataFrame(
                {
                    "f_Hz": np.asarray(rec["x"], dtype=float),
                    "input": inp,
                    "sensor": sensor,
                    "re": data.real,
                    "im": data.imag,
                }
            )
        )
    return pd.concat(parts, ignore_index=True)


def _uff_name(text, prefix: str, node, direction) -> str:
    text = str(text).strip()
    if text.startswith(prefix + " "):
        return text[len(prefix) + 1 :].strip()
    return f"{int(node)}{'+-'[int(direction) < 0]}{abs(int(direction))}"

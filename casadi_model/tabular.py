"""Fast table writers: CSV text of a whole column at once, at the speed of the I/O.

:func:`csv_bytes` writes the same text as ``DataFrame.to_csv(index=False,
float_format="%.10g", lineterminator="\\n")`` -- byte for byte: floats with ten significant
digits in ``%g`` style (``0``, ``-0``, ``1e-05``, ``0.23562``, ``4.356204292e-10``, ``inf``,
an empty field for NaN), integers as integers, booleans as ``True``/``False``, strings verbatim --
but builds each column as a character matrix with numpy instead of formatting value by value.

How a float is formatted: its decimal exponent ``X`` and ten-digit mantissa ``m`` come from
scaling by a power of ten in float64 and rounding; where that rounding is within 1e-4 of a tie
(about one value in ten thousand) or the value is beyond 1e290 or below 1e-290, the mantissa
and exponent are taken from Python's correctly rounded ``"%.9e"`` instead, so the text is
always the correctly rounded one. Every value's characters go into fixed slots (sign, the
``0.000`` of small numbers, ten digits each followed by a possible decimal point, the exponent);
a mask says which slots are used, and the row text is the masked matrix read in row order.

Tables whose text needs quoting (a comma, quote or line break in a string or a column name) or
whose columns are of another type are written by pandas itself.

Examples
--------
>>> import pandas as pd
>>> csv_bytes(pd.DataFrame({"v": ["a", "b"], "x_m": [0.23562, -1e-5], "n": [1, 20]}))
b'v,x_m,n\\na,0.23562,1\\nb,-1e-05,20\\n'
"""

from __future__ import annotations

import collections
import functools
import io
import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pandas as pd

DIGITS = 10
TIE_WINDOW = 1e-4  # distance from a rounding tie below which Python rounds instead
_EXTREME = (1e-290, 1e290)
ROWS = 8192  # rows formatted at once: the slot matrices stay in cache
_SPECIAL = "\",\n\r"


_POW10 = np.array([float(f"1e{k}") for k in range(-350, 351)])  # 10^k, k = -350..350


def _digit_table(width: int, count: int) -> np.ndarray:
    """ASCII digits (count, width) of 0..count-1, zero-padded."""
    i = np.arange(count)[:, None]
    return (48 + (i // 10 ** np.arange(width - 1, -1, -1)[None, :]) % 10).astype(np.uint8)


_DIGITS5 = _digit_table(5, 10**5)
_TRAILING5 = np.cumprod(_DIGITS5[:, ::-1] == 48, axis=1).sum(axis=1)  # trailing zeros
_EXP3 = _digit_table(3, 400)


def _mantissa_exponent(a: np.ndarray):
    """Ten-digit mantissas ``m`` (int64, 1e9 <= m < 1e10) and exponents ``X`` of positive
    finite ``a``, correctly rounded (``a ~ m 10^(X - 9)``)."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        e = np.floor(np.log10(a)).astype(np.int64)
        np.clip(e, -330, 330, out=e)
        y = a * _POW10[(DIGITS - 1) - e + 350]
        low, high = y < 10.0 ** (DIGITS - 1), y >= 10.0**DIGITS
        off = low | high
        if off.any():
            e = e - low + high
            y[off] = a[off] * _POW10[(DIGITS - 1) - e[off] + 350]
        fl = np.floor(y)
        slow = np.abs(y - fl - 0.5) < TIE_WINDOW
        slow |= (a < _EXTREME[0]) | (a > _EXTREME[1])
        m = (fl + (y - fl >= 0.5)).astype(np.int64)
    carry = m >= 10**DIGITS
    if carry.any():
        m[carry] //= 10
        e = e + carry
    for i in np.flatnonzero(slow):
        digits, exp = f"{a[i]:.{DIGITS - 1}e}".split("e")
        m[i], e[i] = int(digits.replace(".", "")), int(exp)
    return m, e


def float_slots(x) -> tuple[list, list]:
    """``(chars, keep)``: lists of (n,) slots; the ``%.10g`` text of value ``i`` of ``x`` is
    the ``chars[s][i]`` with ``keep[s][i]``, in slot order (NaN: empty). Only the slots some
    value uses are built.

    Examples
    --------
    >>> c, k = float_slots([0.0001, 123.5, -2.5e-7, float("inf"), -0.0, 1e100])
    >>> [as_text(c, k, i) for i in range(6)]
    ['0.0001', '123.5', '-2.5e-07', 'inf', '-0', '1e+100']
    """
    x = np.asarray(x, dtype=float).ravel()
    n = x.size
    a = np.abs(x)
    regular = np.isfinite(x) & (a != 0)
    everything = bool(regular.all())
    if everything:
        m, X = _mantissa_exponent(a)
    else:
        m = np.full(n, 10 ** (DIGITS - 1), dtype=np.int64)
        X = np.zeros(n, dtype=np.int64)
        m[regular], X[regular] = _mantissa_exponent(a[regular])
    hi, lo = np.divmod(m, 10**5)
    digits = np.empty((n, DIGITS), dtype=np.uint8)
    digits[:, :5] = np.take(_DIGITS5, hi, axis=0)
    digits[:, 5:] = np.take(_DIGITS5, lo, axis=0)
    digits = digits.T.copy()  # digit k of every value: one contiguous row
    nd = DIGITS - np.where(lo == 0, 5 + np.take(_TRAILING5, hi), np.take(_TRAILING5, lo))
    fixed = (X >= -4) & (X < DIGITS)
    small = fixed & (X < 0)
    big = fixed & (X >= 0)
    sci = ~fixed
    if not everything:
        small &= regular
        sci &= regular
        big &= regular
    shown = np.where(big, np.maximum(nd, X + 1), nd)
    point = np.where(big, X, 0)
    point = np.where(~small & (nd > point + 1), point, -1)
    if not everything:
        shown[~regular] = 0
        point[~regular] = -1
    chars, keep = [], []

    def slot(c, k):
        chars.append(np.broadcast_to(np.asarray(c, dtype=np.uint8), (n,)))
        keep.append(np.broadcast_to(np.asarray(k, dtype=bool), (n,)))

    sign = np.signbit(x) & ~np.isnan(x)
    if sign.any():
        slot(ord("-"), sign)
    if small.any():
        zeros = np.where(small, -X - 1, 0)
        slot(ord("0"), small)
        slot(ord("."), small)
        for k in range(3):
            if (zeros > k).any():
                slot(ord("0"), zeros > k)
    points = set(np.unique(point[point >= 0]).tolist())
    for k in range(int(shown.max()) if n else 0):
        slot(digits[k], True if everything and k == 0 else shown > k)
        if k in points:
            slot(ord("."), point == k)
    if sci.any():
        expo = np.abs(X)
        slot(ord("e"), sci)
        slot(np.where(X < 0, ord("-"), ord("+")), sci)
        e3 = np.take(_EXP3, np.minimum(expo, 399), axis=0).T
        if (sci & (expo >= 100)).any():
            slot(e3[0], sci & (expo >= 100))
        slot(e3[1], sci)
        slot(e3[2], sci)
    if not everything:  # zeros, infinities: "0" / "inf" in slots of their own
        zero = (a == 0)
        inf = np.isinf(x)
        if zero.any():
            slot(ord("0"), zero)
        if inf.any():
            for ch in b"inf":
                slot(ch, inf)
    return chars, keep


def as_text(chars: list, keep: list, i: int) -> str:
    """The text of row ``i`` of slots ``(chars, keep)``."""
    return bytes(int(c[i]) for c, k in zip(chars, keep) if k[i]).decode()


def int_slots(x) -> tuple[list, list]:
    """``(chars, keep)`` of integers in decimal (as ``str(int)``).

    Examples
    --------
    >>> c, k = int_slots([0, -12, 305])
    >>> [as_text(c, k, i) for i in range(3)]
    ['0', '-12', '305']
    """
    x = np.asarray(x, dtype=np.int64)
    a = np.abs(x)
    width = max(1, len(str(int(a.max())))) if x.size else 1
    chars = np.zeros((x.size, width + 1), dtype=np.uint8)
    keep = np.zeros(chars.shape, dtype=bool)
    chars[:, 0] = ord("-")
    keep[:, 0] = x < 0
    rest = a.copy()
    for i in range(width, 0, -1):
        chars[:, i] = 48 + rest % 10
        keep[:, i] = (rest > 0) | (i == width)
        rest //= 10
    return list(chars.T), list(keep.T)


def text_slots(values) -> tuple[list, list] | None:
    """``(chars, keep)`` of strings (``None`` when one is not a string or needs quoting)."""
    codes, uniques = pd.factorize(np.asarray(values, dtype=object), use_na_sentinel=False)
    texts = list(uniques)
    if not all(isinstance(t, str) for t in texts) or any(
            c in t for t in texts for c in _SPECIAL):
        return None
    encoded = [t.encode("utf-8") for t in texts]
    width = max([len(t) for t in encoded] + [1])
    table = np.zeros((len(encoded) or 1, width), dtype=np.uint8)
    lengths = np.zeros(len(encoded) or 1, dtype=np.int64)
    for i, t in enumerate(encoded):
        table[i, :len(t)] = np.frombuffer(t, dtype=np.uint8)
        lengths[i] = len(t)
    chars = [np.take(table[:, k], codes) for k in range(width)]
    keep = [np.take(lengths > k, codes) for k in range(width)]
    return chars, keep


def column_slots(series: pd.Series):
    """The slots of one column, or ``None`` when pandas must write it."""
    if not isinstance(series.dtype, np.dtype):  # extension types (nullable, categorical)
        return None
    kind = series.dtype.kind
    if kind == "f":
        return float_slots(series.to_numpy())
    if kind in "iu":
        return int_slots(series.to_numpy())
    if kind == "b":
        return text_slots(np.where(series.to_numpy(), "True", "False"))
    if kind == "O":
        return text_slots(series.to_numpy(dtype=object))
    return None


def _pandas_text(frame: pd.DataFrame, header: bool) -> bytes:
    buf = io.StringIO()
    frame.to_csv(buf, index=False, header=header, float_format=f"%.{DIGITS}g",
                 lineterminator="\n")
    return buf.getvalue().encode("utf-8")


def csv_bytes(frame: pd.DataFrame, header: bool = True) -> bytes:
    """The CSV text of ``frame`` (see module docstring), header line first if asked."""
    names = [str(c) for c in frame.columns]
    if any(ch in name for name in names for ch in _SPECIAL) or frame.columns.has_duplicates:
        return _pandas_text(frame, header)
    parts = []
    for name in frame.columns:
        slots = column_slots(frame[name])
        if slots is None:
            return _pandas_text(frame, header)
        parts.append(slots)
    head = (",".join(names) + "\n").encode("utf-8") if header else b""
    n = len(frame)
    if not parts or n == 0:
        return head if parts else _pandas_text(frame, header)
    always = np.broadcast_to(True, (n,))
    chars, keep = [], []
    for k, (c, m) in enumerate(parts):
        chars += c + [np.broadcast_to(np.uint8(ord("," if k < len(parts) - 1 else "\n")), (n,))]
        keep += m + [always]
    return head + np.stack(chars, axis=1)[np.stack(keep, axis=1)].tobytes()


def write_csv(target, frame: pd.DataFrame, header: bool = True, rows: int = ROWS,
              threads: int | None = None) -> None:
    """Write ``frame`` as CSV to a path or an open binary handle, ``rows`` rows at a time,
    formatted by ``threads`` threads (default: up to 2 as the machine allows; numpy releases
    the GIL) and written in order.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "t.csv"
    >>> write_csv(path, pd.DataFrame({"a": [1.5, 2.0]}))
    >>> path.read_text()
    'a\\n1.5\\n2\\n'
    """
    if isinstance(target, (str, bytes)) or hasattr(target, "__fspath__"):
        with open(target, "wb") as handle:
            write_csv(handle, frame, header, rows, threads)
        return
    starts = list(range(0, len(frame), rows)) or [0]
    threads = threads or min(2, os.cpu_count() or 1)
    text = functools.partial(_rows_text, frame, rows, header)
    if threads == 1 or len(starts) == 1:
        for s in starts:
            target.write(text(s))
        return
    with ThreadPoolExecutor(threads) as pool:
        pending = collections.deque()
        for s in starts:
            pending.append(pool.submit(text, s))
            if len(pending) > 2 * threads:
                target.write(pending.popleft().result())
        while pending:
            target.write(pending.popleft().result())


def _rows_text(frame: pd.DataFrame, rows: int, header: bool, start: int) -> bytes:
    return csv_bytes(frame.iloc[start:start + rows], header and start == 0)

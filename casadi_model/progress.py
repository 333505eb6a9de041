"""A minimal progress bar: drawn on a terminal, silent in CI or when stderr is not a TTY.

Examples
--------
>>> total = 0
>>> for i in progress(range(3), "demo"):
...     total += i
>>> total
3
"""

from __future__ import annotations

import os
import sys
import time


def enabled() -> bool:
    """True when a bar should be drawn (stderr is a terminal and CI is not set)."""
    return sys.stderr.isatty() and not os.environ.get("CI") and not os.environ.get(
        "CASADI_MODEL_QUIET")


def progress(iterable, label: str, total: int | None = None, every_s: float = 0.1):
    """Yield from ``iterable``, drawing ``label [#####.....] k/n`` on stderr when enabled."""
    if not enabled():
        yield from iterable
        return
    if total is None:
        try:
            total = len(iterable)
        except TypeError:
            total = 0
    last = 0.0
    width = 30
    for k, item in enumerate(iterable, 1):
        now = time.monotonic()
        if now - last >= every_s or k == total:
            frac = k / total if total else 0.0
            bar = "#" * int(width * frac) + "." * (width - int(width * frac))
            sys.stderr.write(f"\r{label} [{bar}] {k}/{total or '?'}")
            sys.stderr.flush()
            last = now
        yield item
    sys.stderr.write("\n")

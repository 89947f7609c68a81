"""Compact ``repr`` pieces: numbers to 3 significant digits, vectors, array shapes (so a repr
in a notebook is one to three lines, never a whole array)."""
from __future__ import annotations

import numpy as np


def num(x) -> str:
    """A number to 3 significant digits (``0.333``, ``1e+06``)."""
    return f"{float(x):.3g}"


def vec(x) -> str:
    """A short vector: ``(0, 0.707, 0.707)``."""
    return "(" + ", ".join(num(c) for c in np.asarray(x, dtype=float).reshape(-1)) + ")"


def shape(a) -> str:
    """An array's shape and dtype: ``(H, W, 3) float32`` as ``256x256x3 float32``."""
    if a is None:
        return "none"
    a = np.asarray(a)
    return "x".join(map(str, a.shape)) + f" {a.dtype}"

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


WIDTH = 96  # characters per line of a compact repr


def compact_repr(obj) -> str:
    """``Name(field value, ...)`` of a dataclass instance, a few lines at most: arrays as their
    shape and dtype (never their values), numbers to 3 significant digits, long strings, lists
    and dicts shortened; wrapped at :data:`WIDTH` characters.  Use it as a dataclass's
    ``__repr__ = compact_repr``."""
    import dataclasses

    parts = [f"{f.name} {brief(getattr(obj, f.name))}" for f in dataclasses.fields(obj)
             if f.repr]
    head = f"{type(obj).__name__}("
    lines, line = [], head
    for i, part in enumerate(parts):
        piece = part + (", " if i < len(parts) - 1 else ")")
        if len(line) + len(piece) > WIDTH and line.strip() != head.strip():
            lines.append(line.rstrip())
            line = " " * len(head)
        line += piece
    return "\n".join(lines + [line if parts else head + ")"])


def brief(x, nested: bool = False) -> str:
    """``x`` in a few characters, for :func:`compact_repr`."""
    if isinstance(x, np.ndarray):
        return shape(x)
    if x is None or isinstance(x, (bool, np.bool_)):
        return repr(bool(x) if isinstance(x, np.bool_) else x)
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    if isinstance(x, (float, np.floating)):
        return num(x)
    if isinstance(x, str):
        return repr(x if len(x) <= 40 else x[:37] + "...")
    if isinstance(x, dict):
        if nested or len(x) > 6:
            return f"{{{len(x)} items}}"
        return "{" + ", ".join(f"{k}: {brief(v, True)}" for k, v in x.items()) + "}"
    if isinstance(x, (list, tuple)):
        if nested or len(x) > 4:
            return f"[{len(x)} items]"
        return "(" + ", ".join(brief(v, True) for v in x) + ")"
    text = repr(x)
    return text if len(text) <= 60 and "\n" not in text else f"<{type(x).__name__}>"

"""Small validators shared by the scene dataclasses.

Each takes the value and a ``field`` path (``"lights[1].intensity"``) and either returns a clean
value (float tuples, float64 / int64 NumPy arrays, read-only) or raises :class:`SceneError`
whose message starts with that path and says what is allowed.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from typing import Any, TypeVar

import numpy as np
import numpy.typing as npt

from glshade.model.errors import SceneError, UnknownArgumentError
from glshade.typing import ColorLike, Float64Array, Vec3, Vec3Like

_T = TypeVar("_T")


def _fail(field: str, message: str) -> SceneError:
    return SceneError(f"{field}: {message}")


def finite_float(value: Any, field: str, *, minimum: float | None = None,
                 maximum: float | None = None, strict_min: bool = False) -> float:
    """A finite Python float, optionally bounded (``strict_min``: value must exceed ``minimum``).
    ``value`` may be anything: what is not a number is a SceneError naming ``field``."""
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise _fail(field, f"expected a number, got {value!r}") from None
    if not math.isfinite(out):
        raise _fail(field, f"must be finite, got {out!r}")
    if minimum is not None:
        if strict_min and not out > minimum:
            raise _fail(field, f"must be > {minimum:g}, got {out:g}")
        if not strict_min and out < minimum:
            raise _fail(field, f"must be >= {minimum:g}, got {out:g}")
    if maximum is not None and out > maximum:
        raise _fail(field, f"must be <= {maximum:g}, got {out:g}")
    return out


def vec3(value: Vec3Like, field: str, *, nonnegative: bool = False, nonzero: bool = False,
         broadcast: bool = False) -> Vec3:
    """Three finite floats as a tuple; ``broadcast`` lets a single number stand for all three."""
    if value is None:
        raise _fail(field, "expected 3 numbers, got None")
    arr = np.asarray(value, dtype=object)
    given: Any = (value, value, value) if broadcast and arr.ndim == 0 else value
    try:
        arr = np.asarray(given, dtype=np.float64)
    except (TypeError, ValueError):
        raise _fail(field, f"expected 3 numbers, got {given!r}") from None
    if arr.shape != (3,):
        raise _fail(field, f"expected 3 numbers, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise _fail(field, f"must be finite, got {tuple(arr.tolist())}")
    if nonnegative and np.any(arr < 0):
        raise _fail(field, f"must be >= 0 in every component, got {tuple(arr.tolist())}")
    if nonzero and not np.any(arr != 0):
        raise _fail(field, "must not be the zero vector")
    x, y, z = (float(c) for c in arr)
    return x, y, z


def point(value: Vec3Like, field: str) -> Vec3:
    """A position or direction: three finite floats (:func:`vec3`)."""
    return vec3(value, field)


def color(value: ColorLike, field: str) -> Vec3:
    """A linear RGB colour or intensity: three finite floats >= 0, or one number for grey."""
    return vec3(value, field, nonnegative=True, broadcast=True)


def bounded(*, minimum: float | None = None, maximum: float | None = None,
            strict_min: bool = False) -> Callable[[float, str], float]:
    """A converter ``(value, field) -> float``: :func:`finite_float` with these bounds."""
    def convert(value: float, field: str) -> float:
        return finite_float(value, field, minimum=minimum, maximum=maximum,
                            strict_min=strict_min)
    return convert


def one_of(allowed: tuple[_T, ...]) -> Callable[[_T, str], _T]:
    """A converter ``(value, field) -> value``: :func:`choice` among ``allowed``."""
    def convert(value: _T, field: str) -> _T:
        choice(value, field, allowed)
        return value
    return convert


def float_array(value: npt.ArrayLike, field: str, shape: tuple[int, ...], *,
                nonnegative: bool = False) -> Float64Array:
    """A read-only float64 array of ``shape`` (``-1`` = any length), all finite."""
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise _fail(field, "expected an array of numbers") from None
    _check_shape(arr, field, shape)
    bad = ~np.isfinite(arr)
    if bad.any():
        rows = np.unique(np.nonzero(bad)[0])
        raise _fail(field, f"{_rows(len(rows))} NaN or Inf (first: {_first(rows)}); "
                           "fix or drop those rows before rendering")
    if nonnegative and (arr < 0).any():
        rows = np.unique(np.nonzero(arr < 0)[0])
        raise _fail(field, f"{len(rows)} rows have negative values (first: {_first(rows)})")
    arr.setflags(write=False)
    return arr


def index_array(value: npt.ArrayLike, field: str, count: int) -> npt.NDArray[np.int64]:
    """A read-only int64 (F, 3) face array whose entries index ``count`` vertices."""
    arr = np.asarray(value)
    if arr.dtype.kind not in "iu":
        if arr.dtype.kind == "f" and arr.size and np.all(arr == np.round(arr)):
            arr = arr.astype(np.int64)
        elif arr.size:
            raise _fail(field, f"expected integer vertex indices, got dtype {arr.dtype}")
    arr = np.array(arr, dtype=np.int64)
    _check_shape(arr, field, (-1, 3))
    if arr.size and (arr.min() < 0 or arr.max() >= count):
        bad = np.unique(np.nonzero((arr < 0) | (arr >= count))[0])
        raise _fail(field, f"{len(bad)} faces refer to vertices outside 0..{count - 1} "
                           f"(first: {_first(bad)}; face {bad[0]} is {arr[bad[0]].tolist()})")
    arr.setflags(write=False)
    return arr


def _check_shape(arr: np.ndarray, field: str, shape: tuple[int, ...]) -> None:
    ok = arr.ndim == len(shape) and all(s in (-1, n)
                                        for s, n in zip(shape, arr.shape, strict=True))
    if not ok:
        want = "(" + ", ".join("N" if s == -1 else str(s) for s in shape) + ")"
        raise _fail(field, f"expected shape {want}, got {arr.shape}")


def _first(indices: Sequence[Any] | np.ndarray, n: int = 3) -> str:
    return ", ".join(str(int(i)) for i in indices[:n])


def choice(value: _T, field: str, allowed: tuple[_T, ...]) -> _T:
    """One of ``allowed`` (exact string match); the error suggests the closest."""
    if value not in allowed:
        raise _fail(field, f"{value!r} is not one of {', '.join(map(str, allowed))}"
                           f"{did_you_mean(value, allowed)}")
    return value


def did_you_mean(word: object, options: Iterable[object]) -> str:
    """``"; did you mean 'x'?"`` for the closest of ``options`` to ``word`` (difflib), or ""."""
    import difflib

    if not isinstance(word, str):
        return ""
    close = difflib.get_close_matches(word, [str(o) for o in options], n=1, cutoff=0.6)
    return f"; did you mean {close[0]!r}?" if close else ""


# the largest image side accepted anywhere (GL backends may lower it to the device's limit)
MAX_REFERENCE_SIZE = 16384


def size_pair(size: Any) -> Any:
    """``size`` as (width, height): one whole number N means N x N (as ``--size N`` does);
    anything else is returned as it is, for :func:`check_size` to judge."""
    if isinstance(size, (int, np.integer)) and not isinstance(size, bool):
        return (int(size), int(size))
    return size


def check_size(size: Any, limit: int = MAX_REFERENCE_SIZE) -> tuple[int, int]:
    """(width, height) as ints in 1..limit, or SceneError naming ``size``; one whole number N
    means N x N."""
    size = size_pair(size)
    try:
        w, h = (int(x) for x in size)
        ok = all(float(x) == int(x) for x in size)
    except (TypeError, ValueError):
        raise SceneError(f"size: expected (width, height) in pixels or one number N for "
                         f"N x N, got {size!r}") from None
    if not ok or not (1 <= w <= limit and 1 <= h <= limit):
        raise SceneError(f"size: width and height must be whole numbers in 1..{limit}, "
                         f"got {size!r}")
    return w, h


FRAME_DTYPES = ("float32", "uint8")


def check_frame_dtype(dtype: str, srgb: bool) -> bool:
    """Check ``render``'s dtype / srgb arguments; True for an 8-bit frame."""
    choice(dtype, "dtype", FRAME_DTYPES)
    if not isinstance(srgb, bool):
        raise SceneError(f"srgb: expected True or False, got {srgb!r}")
    if dtype == "float32" and srgb:
        raise SceneError("srgb: only with dtype='uint8' (a float frame stays linear; encode "
                         "it with frame.to_uint8(srgb=True))")
    return dtype == "uint8"


_C = TypeVar("_C", bound=type)


def known_arguments(cls: _C) -> _C:
    """Class decorator (put above ``@dataclass``): an unknown keyword argument raises
    :class:`UnknownArgumentError` ``"Material: unknown argument 'shinines' (did you mean
    'shininess'?); allowed: ..."`` instead of Python's bare TypeError."""
    import functools
    import inspect

    init = cls.__init__  # type: ignore[misc]  # the class's own __init__, wrapped below
    names = tuple(p for p in inspect.signature(init).parameters if p != "self")

    @functools.wraps(init)
    def __init__(self: object, *args: Any, **kwargs: Any) -> None:
        for key in kwargs:
            if key not in names:
                hint = did_you_mean(key, names)
                raise UnknownArgumentError(
                    f"{cls.__name__}: unknown argument {key!r}"
                    f"{hint and ' (' + hint[2:] + ')'}; allowed: {', '.join(names)}")
        init(self, *args, **kwargs)

    cls.__init__ = __init__  # type: ignore[misc]  # replacing __init__ is this decorator's job
    return cls


def _rows(n: int) -> str:
    """``"1 row contains"`` / ``"3 rows contain"``."""
    return "1 row contains" if n == 1 else f"{n} rows contain"

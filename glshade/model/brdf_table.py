"""A tabulated isotropic BRDF: neutral data a :class:`~glshade.model.material.Material` carries.

The table holds f (1/sr, linear RGB) at the bin centres of Rusinkiewicz's half/difference
coordinates, laid out as the MERL format lays them out (so a MERL file maps onto it bin for
bin): ``values[i, j, k]`` is f at

    theta_h = ((i + 1/2) / n_h)^2 * pi/2    (square-root spacing: fine bins near the highlight)
    theta_d = (j + 1/2) / n_d * pi/2
    phi_d   = (k + 1/2) / n_p * pi          (periodic with period pi: f(phi_d) = f(phi_d + pi)
                                             is reciprocity for an isotropic BRDF)

Both twins (``glshade.lighting`` and ``shaders/lighting.glsl``) interpolate it trilinearly
between bin centres (clamped in theta_h and theta_d, wrapped in phi_d).  This module knows no
file format and no GL: ``glshade.brdf`` converts simulated and measured BRDFs into it.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from glshade.model.converted import REQUIRED, Converted
from glshade.model.errors import SceneError
from glshade.model.reprs import compact_repr
from glshade.typing import Float32Array

MAX_TABLE_SIZE = 2048   # bins per axis: GL_MAX_3D_TEXTURE_SIZE is at least 256, llvmpipe 2048


def _checked_values(values: npt.ArrayLike, field: str) -> Float32Array:
    """``values`` as a read-only, C-contiguous float32 table, or SceneError naming ``field``."""
    try:
        with np.errstate(over="ignore"):      # beyond float32 becomes inf, reported below
            arr = np.array(values, dtype=np.float32)
    except (TypeError, ValueError):
        raise SceneError(f"{field}: expected an array of numbers, got "
                         f"{type(values).__name__}") from None
    if arr.ndim == 3:
        arr = np.repeat(arr[..., None], 3, axis=3)
    if arr.ndim != 4 or arr.shape[3] != 3:
        raise SceneError(f"{field}: expected shape (n_theta_h, n_theta_d, n_phi_d, 3), got "
                         f"{arr.shape}")
    if not all(2 <= n <= MAX_TABLE_SIZE for n in arr.shape[:3]):
        raise SceneError(f"{field}: every axis needs 2..{MAX_TABLE_SIZE} bins, got "
                         f"{arr.shape[:3]}")
    bad = np.count_nonzero(~np.isfinite(arr))
    if bad:
        raise SceneError(f"{field}: {bad} values are NaN or infinite (in float32); "
                         "a BRDF table must be finite")
    if arr.min() < 0:
        raise SceneError(f"{field}: must be >= 0 (1/sr), got minimum {arr.min():g}; "
                         "mark bins without data as 0")
    arr = np.ascontiguousarray(arr)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class BrdfTable:
    """A tabulated isotropic BRDF over Rusinkiewicz's half/difference angles.

    Compared by identity (the renderers cache one texture per table).

    Parameters
    ----------
    values : (n_h, n_d, n_p, 3) or (n_h, n_d, n_p) array_like
        f >= 0 in 1/sr at the bin centres of the module docstring, linear RGB (stored float32;
        a 3-D array is grey); every axis has 2..2048 bins.
    name : str
        For titles and logs.

    Attributes
    ----------
    shape : tuple of int
        (n_h, n_d, n_p) bins.
    peak : float
        Max f over the table and channels (1/sr).

    Raises
    ------
    SceneError
        ``values`` of the wrong shape, negative or not finite, or ``name`` not a string.
    """

    __repr__ = compact_repr   # shapes, not values

    values: Converted[npt.ArrayLike, Float32Array] = Converted(REQUIRED, _checked_values,
                                                               path="brdf.values")
    name: str = "table"

    def __post_init__(self) -> None:
        if not isinstance(self.name, str):
            raise SceneError(f"brdf.name: expected a string, got {type(self.name).__name__}")

    @property
    def shape(self) -> tuple[int, int, int]:
        """(n_h, n_d, n_p) bins."""
        return tuple(self.values.shape[:3])

    @property
    def peak(self) -> float:
        """max f over the table and channels (1/sr): bounds what a light can add."""
        return float(self.values.max())

    def bin_centres(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(theta_h (n_h,), theta_d (n_d,), phi_d (n_p,)) in radians."""
        return bin_centres(self.shape)


def bin_centres(shape) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Bin-centre angles (theta_h, theta_d, phi_d), radians, of a table of ``shape`` bins."""
    n_h, n_d, n_p = shape
    theta_h = ((np.arange(n_h) + 0.5) / n_h) ** 2 * (np.pi / 2)
    theta_d = (np.arange(n_d) + 0.5) / n_d * (np.pi / 2)
    phi_d = (np.arange(n_p) + 0.5) / n_p * np.pi
    return theta_h, theta_d, phi_d


def fill_missing(values, valid) -> np.ndarray:
    """``values`` (n_h, n_d, n_p, C) with every bin where ``valid`` (n_h, n_d, n_p) is False
    replaced by the nearest valid bin along theta_d (the last valid one below it, else the
    first above; 0 if the column has none).  Bins without data are those whose centre lies
    below the horizon: filling them keeps the interpolation near grazing angles from being
    pulled to 0 by a neighbour that has no value."""
    values = np.asarray(values)
    valid = np.asarray(valid, dtype=bool)
    j = np.arange(valid.shape[1])[None, :, None]
    below = np.maximum.accumulate(np.where(valid, j, -1), axis=1)
    n = valid.shape[1]
    above = np.flip(np.minimum.accumulate(np.flip(np.where(valid, j, n), 1), axis=1), 1)
    src = np.where(below >= 0, below, np.minimum(above, n - 1))
    filled = np.take_along_axis(values, src[..., None], axis=1)
    has_any = valid.any(axis=1, keepdims=True)
    return np.where(has_any[..., None], filled, 0.0)


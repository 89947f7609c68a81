"""The MERL BRDF ``.binary`` file format (Matusik et al. 2003): :class:`MerlBRDF`,
:func:`read_merl`, :func:`write_merl` (re-exported as ``glshade.brdf.read_merl`` /
``write_merl``; the lookup and tabulation maths is in :mod:`glshade.brdf.merl`).

File layout: three little-endian int32 dims (90, 90, 180), then 3 * 1 458 000 little-endian
float64 values, channel-planar (all red, then all green, then all blue).  Within a channel the
value of bin (i_th, i_td, i_pd) is at i_pd + 180 i_td + 16200 i_th, i.e. a C-order array
[theta_h, theta_d, phi_d] of shape (90, 90, 180).  Physical value (1/sr) = raw * scale with
scale = (1/1500, 1.15/1500, 1.66/1500) for (R, G, B); a negative raw value means "no data".
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from glshade.frame import atomic_write
from glshade.model.brdf_table import BrdfTable, fill_missing
from glshade.model.reprs import compact_repr

DIMS = (90, 90, 180)
N_BINS = DIMS[0] * DIMS[1] * DIMS[2]            # 1 458 000
SCALE = np.array([1.0 / 1500.0, 1.15 / 1500.0, 1.66 / 1500.0])
HEADER_BYTES = 12
FILE_BYTES = HEADER_BYTES + 3 * N_BINS * 8       # 34 992 012
NO_DATA = -1.0                                   # raw value written for bins without data


@dataclass
class MerlBRDF:
    """A MERL table.  raw: (3, 90, 90, 180) float64 as stored in the file, indexed
    [channel, i_theta_h, i_theta_d, i_phi_d]; path: the file it came from (or None)."""

    __repr__ = compact_repr   # shapes, not values

    raw: np.ndarray
    path: str | None = None

    def __post_init__(self):
        self.raw = np.asarray(self.raw, dtype=np.float64)
        if self.raw.shape != (3,) + DIMS:
            raise ValueError(f"MerlBRDF: raw must have shape (3, 90, 90, 180), got "
                             f"{self.raw.shape}")

    @property
    def values(self):
        """Physical values raw * scale (1/sr), (3, 90, 90, 180); "no data" bins are 0."""
        return np.maximum(self.raw, 0.0) * SCALE[:, None, None, None]

    @property
    def valid(self):
        """(90, 90, 180) bool: bins with data in all three channels."""
        return np.all(self.raw >= 0.0, axis=0)

    @classmethod
    def from_values(cls, values, valid=None):
        """Table from physical values (3, 90, 90, 180) (or (90, 90, 180) grey); ``valid``
        (90, 90, 180) bool marks the bins with data (others get raw = -1)."""
        v = np.asarray(values, dtype=np.float64)
        if v.shape == DIMS:
            v = np.broadcast_to(v, (3,) + DIMS)
        if v.shape != (3,) + DIMS:
            raise ValueError(f"values must have shape (3, 90, 90, 180), got {v.shape}")
        raw = v / SCALE[:, None, None, None]
        if valid is not None:
            raw = np.where(np.asarray(valid, bool)[None], raw, NO_DATA)
        return cls(raw=np.ascontiguousarray(raw))

    def to_brdf_table(self):
        """This table, bin for bin, as the renderers' :class:`glshade.BrdfTable`
        (``Material(brdf=...)`` calls it).  The renderers interpolate between bin centres,
        where MERL's own lookup (:func:`glshade.brdf.merl.evaluate`) takes the nearest bin;
        both agree at the centres.  "No data" bins take the nearest bin with data along theta_d
        (:func:`~glshade.model.brdf_table.fill_missing`)."""
        return BrdfTable(fill_missing(np.moveaxis(self.values, 0, -1), self.valid),
                         name=str(self.path) if self.path else "MERL table")


# --------------------------------------------------------------------------- file I/O


def read_merl(path):
    """Read a MERL ``.binary`` file -> :class:`MerlBRDF`.

    Raises ValueError naming the file when it is truncated, has trailing bytes, other dims
    than 90 x 90 x 180, or non-finite values (OSError if it cannot be opened)."""
    path = os.fspath(path)
    with open(path, "rb") as fh:
        blob = fh.read(FILE_BYTES + 1)
    if len(blob) < HEADER_BYTES:
        raise ValueError(f"{path}: not a MERL BRDF file: {len(blob)} bytes, shorter than the "
                         f"{HEADER_BYTES}-byte header")
    dims = tuple(int(v) for v in np.frombuffer(blob[:HEADER_BYTES], dtype="<i4"))
    if dims != DIMS:
        raise ValueError(f"{path}: not a MERL BRDF file: header dims {dims}, expected {DIMS}")
    if len(blob) != FILE_BYTES:
        what = "truncated" if len(blob) < FILE_BYTES else "has trailing data"
        size = os.path.getsize(path)
        raise ValueError(f"{path}: MERL BRDF file {what}: {size} bytes, expected {FILE_BYTES} "
                         f"(12-byte header + 3 x 1458000 float64)")
    raw = np.frombuffer(blob[HEADER_BYTES:], dtype="<f8").astype(np.float64)
    bad = np.count_nonzero(~np.isfinite(raw))
    if bad:
        raise ValueError(f"{path}: corrupted MERL BRDF file: {bad} non-finite values")
    return MerlBRDF(raw=raw.reshape((3,) + DIMS), path=path)


def write_merl(path, brdf):
    """Write a :class:`MerlBRDF` (its raw values, bit for bit) or physical values
    (3, 90, 90, 180) to a MERL ``.binary`` file; returns the path."""
    table = brdf if isinstance(brdf, MerlBRDF) else MerlBRDF.from_values(brdf)
    if not np.all(np.isfinite(table.raw)):
        raise ValueError(f"{path}: refusing to write non-finite values")
    path = os.fspath(path)

    def write(fh):
        fh.write(np.asarray(DIMS, dtype="<i4").tobytes())
        fh.write(np.ascontiguousarray(table.raw, dtype="<f8").tobytes())

    atomic_write(Path(path), write)       # never a half-written file
    return path

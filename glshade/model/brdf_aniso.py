"""A tabulated anisotropic BRDF: neutral data a :class:`~glshade.model.material.Material`
carries; rendering it needs per-vertex tangents (``Mesh.tangents``).

Each direction W of the pair is mapped to a point of the unit disk by the Lambert azimuthal
equal-area projection about N, measured in the shading frame (T', B, N) with T' = the tangent
made orthogonal to N and B = N x T':

    (a, b) = (W.T', W.B) / sqrt(1 + max(N.W, 0))      (|(a, b)| = sqrt(1 - cos theta))

so the pole is the centre, the horizon the unit circle and equal areas of the disk are equal
solid angles (about 5 deg per node step at the pole, 7 at the horizon for n = 32).  No angle
is computed: the coordinates are dot products, a square root and a division, exact to float32
rounding in GLSL (an atan on llvmpipe is good to ~3e-6 rad, which a steep table turns into
1-level flips), and the map has no singular point (phi is undefined at the pole, the
half-vector azimuth at every highlight's centre).  ``values[i, j, k, l]`` is f at the nodes

    a_i = -1 + 2 i / (n - 1),  b_j likewise (incident L),  a_k, b_l (exitant V)

of a regular n x n grid over [-1, 1]^2 per direction (a node on or outside the disk stands
for the direction on its ray just above the horizon: :func:`node_directions`).  Both twins
(``glshade.lighting.aniso_lookup`` and its GLSL twin) interpolate it 4-linearly between nodes,
clamped to the grid.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from glshade.model.converted import REQUIRED, Converted
from glshade.model.errors import SceneError
from glshade.model.reprs import compact_repr
from glshade.typing import Float32Array

MAX_ANISO_NODES = 45     # n * n <= 2048: the texture's depth (GL_MAX_3D_TEXTURE_SIZE, llvmpipe)


def _checked(values: npt.ArrayLike, field: str) -> Float32Array:
    """``values`` as a read-only, C-contiguous float32 table, or SceneError naming ``field``."""
    shape = np.shape(values)
    if len(shape) not in (4, 5) or len(set(shape[:4])) != 1 or \
            (len(shape) == 5 and shape[4] != 3):
        raise SceneError(f"{field}: expected shape (n, n, n, n, 3) for an anisotropic "
                         f"table, got {shape}")
    if not 2 <= shape[0] <= MAX_ANISO_NODES:
        raise SceneError(f"{field}: an anisotropic table needs 2..{MAX_ANISO_NODES} nodes "
                         f"per axis (n * n texture layers <= 2048), got {shape[0]}")
    try:
        with np.errstate(over="ignore"):
            arr = np.array(values, dtype=np.float32)
    except (TypeError, ValueError):
        raise SceneError(f"{field}: expected an array of numbers, got "
                         f"{type(values).__name__}") from None
    if arr.ndim == 4:
        arr = np.repeat(arr[..., None], 3, axis=4)
    bad = np.count_nonzero(~np.isfinite(arr))
    if bad:
        raise SceneError(f"{field}: {bad} values are NaN or infinite (in float32); "
                         "a BRDF table must be finite")
    if arr.min() < 0:
        raise SceneError(f"{field}: must be >= 0 (1/sr), got minimum {arr.min():g}")
    arr = np.ascontiguousarray(arr)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class AnisotropicBrdfTable:
    """A tabulated anisotropic BRDF on the equal-area disk nodes of the module docstring.

    Compared by identity (the renderers cache one texture per table).

    Parameters
    ----------
    values : (n, n, n, n, 3) or (n, n, n, n) array_like
        f >= 0 in 1/sr at the nodes (a_i, b_j) of L and (a_k, b_l) of V, linear RGB (stored
        float32; a 4-D array is grey); 2 <= n <= 45.
    name : str
        For titles and logs.

    Attributes
    ----------
    n : int
        Nodes per disk axis.
    peak : float
        Max f over the table and channels (1/sr).

    Raises
    ------
    SceneError
        ``values`` of the wrong shape, negative or not finite, or ``name`` not a string.
    """

    __repr__ = compact_repr   # shapes, not values

    values: Converted[npt.ArrayLike, Float32Array] = Converted(REQUIRED, _checked,
                                                               path="brdf.values")
    name: str = "anisotropic table"

    def __post_init__(self) -> None:
        if not isinstance(self.name, str):
            raise SceneError(f"brdf.name: expected a string, got {type(self.name).__name__}")

    @property
    def n(self) -> int:
        """Nodes per disk axis."""
        return int(self.values.shape[0])

    @property
    def peak(self) -> float:
        """max f over the table and channels (1/sr): bounds what a light can add."""
        return float(self.values.max())

    def directions(self) -> np.ndarray:
        """(n, n, 3) unit directions of the nodes (:func:`node_directions`)."""
        return node_directions(self.n)


HORIZON_COS = 1e-4   # nodes on or outside the disk's edge sample f at this cos(theta) > 0


def node_directions(n: int) -> np.ndarray:
    """(n, n, 3) unit directions, local frame (tangent +x, N = +z), of the grid nodes
    (a_i, b_j): the inverse projection cos theta = 1 - r^2, (x, y) = (a, b) sqrt(2 - r^2);
    nodes on or outside the disk's edge are pulled in along their ray to
    cos theta = HORIZON_COS, just above the horizon (where f is defined: BRDFs are 0 at and
    below it, and a 0 there would darken every grazing interpolation)."""
    t = np.linspace(-1.0, 1.0, n)
    a, b = np.meshgrid(t, t, indexing="ij")
    r = np.hypot(a, b)
    r_max = np.sqrt(1.0 - HORIZON_COS)
    scale = np.where(r > r_max, r_max / np.maximum(r, 1e-300), 1.0)
    a, b = a * scale, b * scale
    r2 = a * a + b * b
    s = np.sqrt(2.0 - r2)
    return np.stack([a * s, b * s, 1.0 - r2], axis=-1)


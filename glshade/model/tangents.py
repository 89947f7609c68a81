"""Per-vertex tangents of a mesh: the azimuth reference of anisotropic BRDFs
(``glshade.model.brdf_aniso``).  Shapes: (N, 3) float64, unit, in object space like the
normals; the shaders make them orthogonal to the (interpolated) normal themselves.
"""
from __future__ import annotations

import numpy as np

from glshade.model import validate as v
from glshade.model.errors import SceneError

PARALLEL_SIN = 1e-3   # a tangent within ~0.06 deg of its normal gives no usable azimuth


def checked_tangents(tangents, normals: np.ndarray, used: np.ndarray) -> np.ndarray:
    """``tangents`` (N, 3) validated against the vertex ``normals`` (N, 3) and normalised, as a
    read-only float64 array.  SceneError naming ``tangents`` for a wrong shape, NaN / Inf, a
    zero tangent or one parallel to its normal at a vertex a face uses (``used`` (N,) bool);
    vertices with a zero normal are not checked against it."""
    t = v.float_array(tangents, "tangents", (len(normals), 3))
    length = np.linalg.norm(t, axis=1)
    zero = np.nonzero(used & ~(length > 1e-20))[0]
    if len(zero):
        raise SceneError(f"tangents: {len(zero)} vertices have a zero tangent (first: "
                         f"{', '.join(map(str, zero[:3]))}); give every vertex a direction in "
                         "its surface, or derive them with Mesh.with_tangents(axis=...)")
    unit = t / np.where(length > 1e-20, length, 1.0)[:, None]
    sin = np.linalg.norm(np.cross(unit, normals), axis=1)
    has_n = np.any(normals != 0, axis=1)
    parallel = np.nonzero(used & has_n & (sin < PARALLEL_SIN))[0]
    if len(parallel):
        raise SceneError(f"tangents: {len(parallel)} tangents are parallel to their vertex "
                         f"normal (first: {', '.join(map(str, parallel[:3]))}), so they give "
                         "no azimuth; a tangent must lie in (or across) the surface")
    unit.setflags(write=False)
    return unit


def tangents_from_axis(normals: np.ndarray, axis, used: np.ndarray | None = None) -> np.ndarray:
    """(N, 3) unit tangents: the fixed object-space ``axis`` (3,) projected onto each vertex's
    tangent plane, a - (a.n) n.  SceneError naming ``axis`` where it is (nearly) parallel to
    a vertex normal (the projection vanishes: a sphere's poles for the axis through them)."""
    a = np.asarray(v.vec3(axis, "axis"), dtype=np.float64)
    if not np.linalg.norm(a) > 0:
        raise SceneError("axis: the tangent axis must not be zero")
    a = a / np.linalg.norm(a)
    t = a[None, :] - (normals @ a)[:, None] * normals
    length = np.linalg.norm(t, axis=1)
    used = np.ones(len(normals), bool) if used is None else used
    bad = np.nonzero(used & np.any(normals != 0, axis=1) & (length < PARALLEL_SIN))[0]
    if len(bad):
        raise SceneError(f"axis: {vec_str(a)} is parallel to the normal at {len(bad)} "
                         f"vertices (first: {', '.join(map(str, bad[:3]))}), where it gives no "
                         "tangent; pick another axis or give tangents explicitly")
    t = np.where(length[:, None] > 0, t / np.where(length > 0, length, 1.0)[:, None], a)
    return t


def vec_str(a) -> str:
    return "(" + ", ".join(f"{x:g}" for x in a) + ")"

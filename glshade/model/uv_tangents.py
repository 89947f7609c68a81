"""Per-vertex tangent frames from texture coordinates, in the MikkTSpace convention the common
tools bake tangent-space normal maps in: T along increasing u, B along increasing v
(OpenGL / glTF "green up"), T made orthogonal to the vertex normal, and a sign w with
B = w (N x T).

Shapes: (N, 4) float64: unit tangent xyz (object space, like the normals) and w = +1 or -1.
Faces add their UV-derivative tangent and bitangent to their corners, weighted by the corner
angle (as MikkTSpace does); a vertex whose faces give no usable direction (degenerate UVs)
gets any unit vector orthogonal to its normal, w = 1.  A vertex shared by faces of both
handednesses (mirrored UVs) is split when the Mesh is made (:func:`split_mirrored`).
"""
from __future__ import annotations

import weakref

import numpy as np

_CACHE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def split_mirrored(faces: np.ndarray, uvs: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """Where mirrored texture coordinates meet (a vertex whose faces map the image with both
    handednesses: a symmetric model whose halves share one UV island), the vertex is
    duplicated for its mirrored faces, as MikkTSpace splits it: one tangent frame per
    handedness, instead of their average (which cancels).  Returns (index, faces): index
    (M,) the input vertex of each output vertex (the first N are the inputs), faces (F, 3)
    into them; None when no vertex needs it.  Faces with degenerate texture coordinates take
    no side."""
    u, v = uvs[:, 0], uvs[:, 1]
    a, b, c = faces[:, 0], faces[:, 1], faces[:, 2]
    ua, va = u[a], v[a]
    det = (u[b] - ua) * (v[c] - va) - (u[c] - ua) * (v[b] - va)
    flipped = det < -1e-20
    if not flipped.any() or not (det > 1e-20).any():    # one handedness: nothing to split
        return None
    n = len(uvs)
    right = np.zeros(n, bool)
    mirrored = np.zeros(n, bool)
    right[faces[det > 1e-20].reshape(-1)] = True
    mirrored[faces[flipped].reshape(-1)] = True
    both = right & mirrored
    if not both.any():
        return None
    split = np.flatnonzero(both)
    new_id = np.full(n, -1, np.int64)
    new_id[split] = n + np.arange(len(split))
    out = faces.copy()
    corners = out[flipped]
    out[flipped] = np.where(new_id[corners] >= 0, new_id[corners], corners)
    return np.concatenate([np.arange(n), split]), out


def uv_tangents(mesh) -> np.ndarray:
    """(N, 4) read-only tangent frames of ``mesh`` (which must have ``uvs``), cached per mesh."""
    out = _CACHE.get(mesh)
    if out is None:
        out = tangent_frames(mesh.positions, mesh.faces, mesh.normals, mesh.uvs)
        out.setflags(write=False)
        _CACHE[mesh] = out
    return out


def tangent_frames(positions: np.ndarray, faces: np.ndarray, normals: np.ndarray,
                   uvs: np.ndarray) -> np.ndarray:
    """(N, 4) tangents and bitangent signs from (N, 3) positions, (F, 3) faces, (N, 3) unit
    normals and (N, 2) texture coordinates (module docstring)."""
    p, uv = positions[faces], uvs[faces]                       # (F, 3, 3), (F, 3, 2)
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    d1, d2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    det = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
    ok = np.abs(det) > 1e-20
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)[:, None]
    t = (e1 * d2[:, 1:2] - e2 * d1[:, 1:2]) * inv             # d P / d u
    b = (e2 * d1[:, 0:1] - e1 * d2[:, 0:1]) * inv             # d P / d v
    t, b = _unit(t), _unit(b)
    acc_t = np.zeros_like(positions)
    acc_b = np.zeros_like(positions)
    for k in range(3):
        a, c = p[:, (k + 1) % 3] - p[:, k], p[:, (k + 2) % 3] - p[:, k]
        cos = np.sum(_unit(a) * _unit(c), axis=1)
        angle = np.arccos(np.clip(cos, -1.0, 1.0))[:, None]
        np.add.at(acc_t, faces[:, k], angle * t)
        np.add.at(acc_b, faces[:, k], angle * b)
    n = normals
    t = acc_t - np.sum(acc_t * n, axis=1, keepdims=True) * n     # Gram-Schmidt against N
    length = np.linalg.norm(t, axis=1)
    fallback = _any_orthogonal(n)
    t = np.where(length[:, None] > 1e-12, t / np.where(length > 1e-12, length, 1.0)[:, None],
                 fallback)
    w = np.where(np.sum(np.cross(n, t) * acc_b, axis=1) < 0.0, -1.0, 1.0)
    return np.concatenate([t, w[:, None]], axis=1)


def _unit(x: np.ndarray) -> np.ndarray:
    length = np.linalg.norm(x, axis=-1, keepdims=True)
    return np.where(length > 0, x / np.where(length > 0, length, 1.0), 0.0)


def _any_orthogonal(n: np.ndarray) -> np.ndarray:
    """(N, 3) unit vectors orthogonal to the rows of ``n`` (x axis where n is zero)."""
    axis = np.where(np.abs(n[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    t = axis - np.sum(axis * n, axis=1, keepdims=True) * n
    return _unit(t)

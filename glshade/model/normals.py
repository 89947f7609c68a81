"""Vertex normals from geometry: coincident-vertex merging and creased normals (the plain
area-weighted ones are :func:`glshade.model.mesh.area_weighted_normals`).

Shapes: positions (N, 3) float64; faces (F, 3) int64; per-vertex attributes (N, k).
"""
from __future__ import annotations

import math

import numpy as np

from glshade.lighting import safe_normalize
from glshade.model.double_sided import fold_twins, unmerge_zero_normals, vertex_normals


def merge_coincident(positions: np.ndarray, faces: np.ndarray, *attributes):
    """Merge vertices whose position and every given attribute are bitwise equal.

    Formats that store each triangle separately (STL, triangle soups) repeat a shared corner
    once per face; merged, area-weighted normals can smooth across the faces. Attributes
    (None or (N, k) arrays, such as file normals or colours) take part in the key, so vertices
    split on purpose (a hard edge with two normals) stay split.
    Returns (positions (M, 3), faces (F, 3), *attributes (M, k) or None); M <= N.
    """
    given = [a for a in attributes if a is not None]
    key = np.concatenate([positions] + given, axis=1) if given else positions
    key = key + 0.0        # -0.0 and 0.0 are the same position
    first, inverse = unique_rows(key)
    if len(first) == len(positions):
        return (positions, faces) + tuple(attributes)
    order = np.argsort(first)          # keep the file's vertex order (first occurrence)
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    keep = first[order]
    new_faces = rank[inverse.reshape(-1)][faces]
    return (positions[keep], new_faces) + tuple(None if a is None else a[keep]
                                                 for a in attributes)


def merged_with_note(positions, faces, normals, colors, uvs=None):
    """:func:`merge_coincident` of positions with file normals, colours (None or (N, 3)) and
    texture coordinates (None or (N, 2));
    then faces stored twice with opposite winding are kept once
    (:func:`glshade.model.double_sided.fold_twins`), and where merging would still make a
    zero normal (computed normals only) the file's own vertices are kept.

    Returns (positions, faces, normals, colors, notes: what was done, two_sided: True when
    twins were folded, so the mesh must be lit on both sides, uvs)."""
    n_before = len(positions)
    file_positions, file_faces, file_colors, file_uvs = positions, faces, colors, uvs
    positions, faces, normals, colors, uvs = merge_coincident(positions, faces, normals, colors,
                                                              uvs)
    notes: list[str] = []
    if len(positions) < n_before:
        notes.append(f"merged {n_before} vertices into {len(positions)} (coincident vertices "
                     "repeated per triangle)")
    keep, folded = fold_twins(faces)
    if folded:
        faces, file_faces = faces[keep], file_faces[keep]
        notes.append(folded)
    if normals is None and len(positions) < n_before:
        faces, extra = unmerge_zero_normals(faces, file_faces,
                                            vertex_normals(positions, faces),
                                            vertex_normals(file_positions, file_faces),
                                            len(positions))
        if len(extra):
            positions = np.concatenate([positions, file_positions[extra]])
            if colors is not None:
                colors = np.concatenate([colors, file_colors[extra]])
            if uvs is not None:
                uvs = np.concatenate([uvs, file_uvs[extra]])
            notes.append(f"kept {len(extra)} file vertices unmerged: merged, the faces "
                         "around them face opposite ways and their normals would cancel")
    return positions, faces, normals, colors, tuple(notes), bool(folded), uvs


def creased_normals(positions: np.ndarray, faces: np.ndarray, crease_angle: float,
                    cross: np.ndarray):
    """Area-weighted normals that stay split across edges sharper than ``crease_angle``.

    Each face corner averages (area-weighted) the faces around its vertex whose normal is
    within ``crease_angle`` degrees of its own face's normal, as modelling tools' auto-smooth
    does; corners of one vertex that end with different normals become separate vertices.
    ``cross``: (F, 3) face cross products (v1 - v0) x (v2 - v0), twice the area-weighted normal.
    Returns (corner_vertex (M,) indices into the input vertices, faces (F, 3) into the M new
    vertices, normals (M, 3) unit or zero).
    Zero-area faces take no part in the pairing (their corners get the vertex's plain
    area-weighted normal): a file with thousands of degenerate faces around one vertex would
    otherwise pair every corner with every face there (degree squared rows).
    """
    live = np.any(cross != 0, axis=1)
    if not live.all():
        return _creased_skipping_degenerate(positions, faces, crease_angle, cross, live)
    unit = safe_normalize(cross)
    corner_vertex = faces.reshape(-1)                        # (3F,) vertex of each corner
    corner_face = np.repeat(np.arange(len(faces)), 3)        # (3F,) its face
    by_vertex = np.argsort(corner_vertex, kind="stable")     # corners grouped by vertex
    count = np.bincount(corner_vertex, minlength=len(positions))
    start = np.concatenate([[0], np.cumsum(count)[:-1]])
    # every (corner c, face g around c's vertex) pair: sum(degree^2) rows
    per_corner = count[corner_vertex]
    pair_corner = np.repeat(np.arange(len(corner_vertex)), per_corner)
    offset = np.arange(len(pair_corner)) - np.repeat(np.cumsum(per_corner) - per_corner,
                                                     per_corner)
    pair_face = corner_face[by_vertex[start[corner_vertex[pair_corner]] + offset]]
    cos_limit = math.cos(math.radians(crease_angle))
    own = unit[corner_face[pair_corner]]
    near = np.einsum("ij,ij->i", own, unit[pair_face]) >= cos_limit - 1e-12
    near |= corner_face[pair_corner] == pair_face           # a face always counts itself
    picked, weight = pair_corner[near], cross[pair_face[near]]
    acc = np.stack([np.bincount(picked, weight[:, k], len(corner_vertex)) for k in range(3)], 1)
    normals = safe_normalize(acc)
    # corners of one vertex share a new vertex exactly when their normals agree bitwise
    first, inverse = unique_rows(np.concatenate([corner_vertex[:, None].astype(np.float64),
                                                 normals + 0.0], axis=1))
    return corner_vertex[first], inverse.reshape(faces.shape), normals[first]


def _creased_skipping_degenerate(positions, faces, crease_angle, cross, live):
    """:func:`creased_normals` of the ``live`` (non-zero-area) faces; the other faces' corners
    become vertices of their own with the plain area-weighted normal of the live faces."""
    index, out = np.zeros(0, np.int64), np.empty_like(faces)
    normals = np.zeros((0, 3))
    if live.any():
        index, out[live], normals = creased_normals(positions, faces[live], crease_angle,
                                                    cross[live])
    dead = np.unique(faces[~live])
    acc = np.zeros((len(positions), 3))
    for k in range(3):
        np.add.at(acc, faces[live, k], cross[live])
    out[~live] = len(index) + np.searchsorted(dead, faces[~live])
    return (np.concatenate([index, dead]), out,
            np.concatenate([normals, safe_normalize(acc[dead])]))


def unique_rows(key: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(first index of each distinct row, sorted by row; (R,) index of each row's group) of a
    (R, k) float64 array, rows compared bitwise (faster than ``np.unique(axis=0)``)."""
    order = np.lexsort(key.T[::-1])
    s = key[order]
    new = np.ones(len(s), bool)
    new[1:] = np.any(s[1:] != s[:-1], axis=1)
    group = np.cumsum(new) - 1
    inverse = np.empty(len(key), np.int64)
    inverse[order] = group
    return order[new], inverse

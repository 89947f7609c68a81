"""Surfaces stored twice with opposite winding (double-sided shells), and the one rule that
keeps vertex merging from cancelling normals.

A file that stores each face twice, once per side, merges (:mod:`glshade.model.normals`) into
vertices shared by faces facing opposite ways: their area-weighted normals cancel, and the
coincident twins z-fight.  :func:`fold_twins` keeps one face of each twin pair (the mesh is
then lit on both sides, ``Mesh.two_sided``), and :func:`unmerge_zero_normals` gives back the
file's own vertices wherever merging still made a zero normal the file did not have.

Shapes: positions (N, 3) float64; faces (F, 3) int64 into the positions.
"""
from __future__ import annotations

import numpy as np

from glshade.lighting import safe_normalize


def twin_pairs(faces: np.ndarray) -> np.ndarray:
    """(P, 2) int64 face indices (first stored, second stored) of faces with the same three
    vertices and opposite winding; a face is in at most one pair (three copies, two one way:
    one pair).  Same-winding duplicates are not twins."""
    s = np.sort(faces, axis=1)
    # an even permutation of the sorted triple keeps the winding, an odd one reverses it
    parity = ((faces[:, 0] == s[:, 0]) & (faces[:, 1] == s[:, 2])) \
        | ((faces[:, 0] == s[:, 1]) & (faces[:, 1] == s[:, 0])) \
        | ((faces[:, 0] == s[:, 2]) & (faces[:, 1] == s[:, 1]))
    index = np.arange(len(faces))
    order = np.lexsort((index, parity, s[:, 2], s[:, 1], s[:, 0]))
    key = np.concatenate([s, parity[:, None]], axis=1)[order]
    group_start = np.ones(len(order), bool)     # a new (triple, parity) run
    group_start[1:] = np.any(key[1:] != key[:-1], axis=1)
    run = np.cumsum(group_start) - 1
    starts = np.nonzero(group_start)[0]
    rank = np.arange(len(order)) - starts[run]  # position within its (triple, parity) run
    triple_start = np.ones(len(order), bool)
    triple_start[1:] = np.any(key[1:, :3] != key[:-1, :3], axis=1)
    triple = np.cumsum(triple_start) - 1
    # the k-th face wound one way pairs with the k-th wound the other way, per triple
    odd = key[:, 3].astype(bool)
    pair_id = triple * (len(faces) + 1) + rank
    even_ids, even_faces = pair_id[~odd], order[~odd]
    odd_ids, odd_faces = pair_id[odd], order[odd]
    common, ie, io = np.intersect1d(even_ids, odd_ids, assume_unique=True, return_indices=True)
    a, b = even_faces[ie], odd_faces[io]
    pairs = np.stack([np.minimum(a, b), np.maximum(a, b)], axis=1)
    return pairs[np.argsort(pairs[:, 0])]


def fold_twins(faces: np.ndarray) -> tuple[np.ndarray, str]:
    """((F,) bool: the faces to keep, one face of each twin pair, chosen so that the kept
    faces of a connected surface are wound consistently (:func:`consistent_sides`); the
    note saying so, "" when there are no twins)."""
    pairs = twin_pairs(faces)
    keep = np.ones(len(faces), bool)
    if len(pairs) == 0:
        return keep, ""
    flip = consistent_sides(faces[pairs[:, 0]])
    keep[np.where(flip, pairs[:, 0], pairs[:, 1])] = False
    note = (f"double-sided: {len(pairs):,} of {len(faces):,} faces are stored twice with "
            "opposite winding (one surface, two sides); each is kept once and the mesh is "
            "lit on both sides (two_sided)")
    return keep, note


def consistent_sides(first: np.ndarray, max_rounds: int = 100_000) -> np.ndarray:
    """(P,) bool: True where the twin pair whose first-stored face is ``first[p]`` (P, 3)
    should keep its other face, so that neighbouring kept faces (sharing an edge) traverse
    it in opposite directions; each connected surface keeps the side of its first pair.

    A 2-colouring by label propagation: every pair takes the smallest pair index it is
    connected to as its root, and its parity relative to that root (one round per step of
    the surface's diameter)."""
    n_pairs = len(first)
    u = first.reshape(-1)
    v = first[:, [1, 2, 0]].reshape(-1)
    owner = np.repeat(np.arange(n_pairs), 3)
    n = int(first.max()) + 1
    edge = np.minimum(u, v) * n + np.maximum(u, v)
    forward = u < v
    order = np.argsort(edge, kind="stable")
    edge, forward, owner = edge[order], forward[order], owner[order]
    start = np.ones(len(edge), bool)
    start[1:] = edge[1:] != edge[:-1]
    head = np.nonzero(start)[0][np.cumsum(start) - 1]        # each edge use's first use
    link = ~start
    a, b = owner[head[link]], owner[link]
    same = forward[head[link]] == forward[link]   # same direction: one of them must flip
    a, b, same = np.concatenate([a, b]), np.concatenate([b, a]), np.concatenate([same, same])
    root = np.arange(n_pairs)
    parity = np.zeros(n_pairs, bool)
    for _ in range(max_rounds):
        cand_root = np.concatenate([root, root[b]])
        cand_parity = np.concatenate([parity, parity[b] ^ same])
        target = np.concatenate([np.arange(n_pairs), a])
        pick = np.lexsort((cand_root, target))
        first_of = np.ones(len(pick), bool)
        first_of[1:] = target[pick[1:]] != target[pick[:-1]]
        best = pick[first_of]                                  # one per pair, in pair order
        if np.array_equal(cand_root[best], root):
            break
        root, parity = cand_root[best], cand_parity[best]
    return parity


def vertex_normals(positions: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(N, 3) area-weighted unit vertex normals, zero where the face normals cancel (or no
    face uses the vertex)."""
    tri = positions[faces]
    cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    acc = np.zeros((len(positions), 3))
    for k in range(3):
        np.add.at(acc, faces[:, k], cross)
    return safe_normalize(acc)


def unmerge_zero_normals(merged_faces: np.ndarray, file_faces: np.ndarray,
                         merged_normals: np.ndarray, file_normals: np.ndarray,
                         n_merged: int) -> tuple[np.ndarray, np.ndarray]:
    """Undo merging where it made a zero normal: (faces (F, 3), extra (E,) file vertex
    indices appended after the ``n_merged`` merged ones).

    ``merged_faces`` and ``file_faces`` list the same faces, into the merged and the file's
    vertices; a corner whose merged vertex has a zero normal while its file vertex's normal
    is not zero uses its file vertex again (appended as vertex ``n_merged + k``)."""
    zero = ~np.any(merged_normals != 0, axis=1)
    file_ok = np.any(file_normals != 0, axis=1)
    redo = zero[merged_faces] & file_ok[file_faces]
    if not redo.any():
        return merged_faces, np.zeros(0, np.int64)
    extra, slot = np.unique(file_faces[redo], return_inverse=True)
    out = merged_faces.copy()
    out[redo] = n_merged + slot.reshape(-1)
    return out, extra

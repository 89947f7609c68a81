"""Generated meshes for tests, demos and benchmarks (built with trimesh.creation).

Smooth primitives carry exact analytic vertex normals; ``cube`` and ``plane`` have one normal
per face (vertices are not shared between faces).

Texture coordinates (``Mesh.uvs``, v = 0 at an image's bottom row): ``plane`` spans [0, 1]^2
over the square; each ``cube`` face spans [0, 1]^2, upright seen from outside (+z up on the
side faces); ``uv_sphere`` is longitude (u, from +x towards +y) by latitude (v = 0 at the
south pole); ``torus`` is the angle around the z axis (u) by the angle around the tube (v,
0 on the outer equator).  The sphere's and torus's seam vertices are duplicated, one copy per
side (positions and analytic normals unchanged, so untextured images are too); ``icosphere``
has none.
"""
from __future__ import annotations

import numpy as np

from glshade.model.material import Material
from glshade.model.mesh import Mesh


def _creation():
    """trimesh.creation, imported on first use (trimesh costs ~0.1 s to import)."""
    import trimesh.creation

    return trimesh.creation


def icosphere(subdivisions: int = 3, radius: float = 1.0, material: Material | None = None,
              **kwargs) -> Mesh:
    """Subdivided icosahedron, 20 * 4**subdivisions faces, radial unit normals.

    Parameters
    ----------
    subdivisions : int
        Times each triangle is split into 4, >= 0.
    radius : float
        Radius in object units.
    material : Material or None
        None: ``Material()``.
    **kwargs
        Other :class:`Mesh` fields (``name``, ``model_matrix``, ``colors``, ...).

    Returns
    -------
    Mesh
        Float64 positions and normals, object space, centred at the origin.
    """
    tm = _creation().icosphere(subdivisions=subdivisions, radius=radius)
    kwargs.setdefault("name", f"icosphere{subdivisions}")
    return _smooth(tm.vertices, tm.faces, tm.vertices / radius, material, **kwargs)


def uv_sphere(segments: int = 32, rings: int = 16, radius: float = 1.0,
              material: Material | None = None, **kwargs) -> Mesh:
    """Latitude-longitude sphere with radial unit normals, its poles on the z axis (v = 0 at
    -z, 1 at +z; u from +x towards +y): the default camera, looking down -z, sees it pole-on,
    so an equirectangular map stands upright after ``rotate = [-90, 0, 0]`` (x by -90 deg).

    Parameters
    ----------
    segments : int
        Divisions around the z axis (longitude).
    rings : int
        Divisions from pole to pole (latitude).
    radius : float
        Radius in object units.
    material : Material or None
        None: ``Material()``.
    **kwargs
        Other :class:`Mesh` fields (``name``, ``model_matrix``, ``colors``, ...).

    Returns
    -------
    Mesh
        Float64 positions and normals, object space, centred at the origin.
    """
    tm = _creation().uv_sphere(radius=radius, count=[rings, segments])
    tm.merge_vertices()
    kwargs.setdefault("name", "uv_sphere")
    p = np.asarray(tm.vertices, dtype=np.float64)
    faces = np.asarray(tm.faces)
    u = _turns(p[:, 1], p[:, 0])
    v = np.arccos(np.clip(-p[:, 2] / radius, -1.0, 1.0)) / np.pi
    pole = np.hypot(p[:, 0], p[:, 1]) <= 1e-9 * radius
    index, faces, uvs = _seam_split(faces, u, v, pole)
    return _smooth(p[index], faces, p[index] / radius, material, uvs=uvs, **kwargs)


def torus(major_radius: float = 1.0, minor_radius: float = 0.35, major_sections: int = 48,
          minor_sections: int = 24, material: Material | None = None, **kwargs) -> Mesh:
    """Torus around the z axis with analytic unit normals.

    Parameters
    ----------
    major_radius : float
        Distance from the z axis to the centre of the tube, object units.
    minor_radius : float
        Radius of the tube, object units.
    major_sections : int
        Divisions around the z axis.
    minor_sections : int
        Divisions around the tube.
    material : Material or None
        None: ``Material()``.
    **kwargs
        Other :class:`Mesh` fields (``name``, ``model_matrix``, ``colors``, ...).

    Returns
    -------
    Mesh
        Float64 positions and normals, object space, centred at the origin.
    """
    tm = _creation().torus(major_radius, minor_radius, major_sections, minor_sections)
    p = np.asarray(tm.vertices, dtype=np.float64)
    ring = p.copy()
    ring[:, 2] = 0.0
    ring *= major_radius / np.linalg.norm(ring, axis=1, keepdims=True)
    normals = (p - ring) / minor_radius
    kwargs.setdefault("name", "torus")
    u = _turns(p[:, 1], p[:, 0])
    v = _turns(p[:, 2], np.linalg.norm(p[:, :2], axis=1) - major_radius)
    index, faces, uvs = _seam_split(np.asarray(tm.faces), u, v, np.zeros(len(p), bool))
    return _smooth(p[index], faces, normals[index], material, uvs=uvs, **kwargs)


def cube(size: float = 1.0, material: Material | None = None, **kwargs) -> Mesh:
    """Axis-aligned cube of edge ``size`` centred at the origin, 12 faces, face normals.

    Parameters
    ----------
    size : float
        Edge length, object units.
    material : Material or None
        None: ``Material()``.
    **kwargs
        Other :class:`Mesh` fields (``name``, ``model_matrix``, ``colors``, ...).

    Returns
    -------
    Mesh
        36 vertices (none shared between faces), one normal per face.
    """
    kwargs.setdefault("name", "cube")
    return _faceted(_creation().box(extents=(size, size, size)), material, **kwargs)


def plane(size: float = 2.0, divisions: int = 1, material: Material | None = None,
          **kwargs) -> Mesh:
    """Square in the z = 0 plane facing +z, split into divisions^2 quads.

    Parameters
    ----------
    size : float
        Edge length, object units, centred at the origin.
    divisions : int
        Quads per edge, >= 1 (2 * divisions^2 triangles).
    material : Material or None
        None: ``Material()``.
    **kwargs
        Other :class:`Mesh` fields (``name``, ``model_matrix``, ``colors``, ...).

    Returns
    -------
    Mesh
        (divisions + 1)^2 vertices, every normal +z.
    """
    t = np.linspace(-size / 2, size / 2, divisions + 1)
    x, y = np.meshgrid(t, t)
    pos = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], axis=1)
    i = np.arange(divisions)
    a = (i[:, None] * (divisions + 1) + i[None, :]).ravel()
    faces = np.concatenate([np.stack([a, a + 1, a + divisions + 2], 1),
                            np.stack([a, a + divisions + 2, a + divisions + 1], 1)])
    normals = np.tile([0.0, 0.0, 1.0], (len(pos), 1))
    uvs = (pos[:, :2] + size / 2) / size
    return Mesh(pos, faces, normals=normals, material=material or Material(),
                name=kwargs.pop("name", "plane"), uvs=uvs, **kwargs)


def _smooth(positions, faces, normals, material, **kwargs) -> Mesh:
    normals = np.asarray(normals, dtype=np.float64)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return Mesh(np.asarray(positions, dtype=np.float64), np.asarray(faces), normals=normals,
                material=material or Material(), **kwargs)


def _faceted(tm, material, **kwargs) -> Mesh:
    p = np.asarray(tm.vertices, dtype=np.float64)[tm.faces].reshape(-1, 3)
    faces = np.arange(len(p)).reshape(-1, 3)
    normals = np.repeat(np.asarray(tm.face_normals, dtype=np.float64), 3, axis=0)
    return Mesh(p, faces, normals=normals, material=material or Material(),
                uvs=_box_uvs(p, normals), **kwargs)


def _box_uvs(p: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """(N, 2) texture coordinates of an axis-aligned box's unshared corners ``p`` with face
    ``normals``: each face spans [0, 1]^2, v up (+z on side faces, +y on top and bottom), u
    to the right seen from outside (u axis = up x normal)."""
    n = np.rint(normals)
    up = np.where(np.abs(n[:, 2:3]) > 0.5, [0.0, 1.0, 0.0], [0.0, 0.0, 1.0])
    right = np.cross(up, n)
    lo, hi = p.min(axis=0), p.max(axis=0)
    centre, extent = (lo + hi) / 2, np.where(hi > lo, hi - lo, 1.0)
    q = p - centre
    u = np.einsum("ij,ij->i", q, right) / (np.abs(right) @ extent) + 0.5
    v = np.einsum("ij,ij->i", q, up) / (np.abs(up) @ extent) + 0.5
    return np.stack([u, v], axis=1)


def _turns(y: np.ndarray, x: np.ndarray) -> np.ndarray:
    """atan2(y, x) in turns, [0, 1) (a value within 1e-9 of a full turn is 0)."""
    t = np.mod(np.arctan2(y, x) / (2 * np.pi), 1.0)
    return np.where(t > 1.0 - 1e-9, 0.0, t)


def _seam_split(faces: np.ndarray, u: np.ndarray, v: np.ndarray, pole: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(source vertex of each new vertex (M,), re-indexed faces (F, 3), uvs (M, 2)) of a
    periodic (u, v) in [0, 1) per vertex: a face that spans a seam (its corners more than
    half a turn apart) takes u + 1 (v + 1) at the corners on the low side; a ``pole`` corner
    takes the mean u of the face's other corners.  Every vertex keeps its index, with its
    own (u, v) where some corner uses that, else with its first other one (a pole); each
    further distinct (u, v) of a vertex is a copy after the originals."""
    cu, cv = u[faces].copy(), v[faces].copy()
    for c in (cu, cv):
        wraps = (c.max(axis=1) - c.min(axis=1)) > 0.5
        c[wraps] = np.where(c[wraps] < 0.5, c[wraps] + 1.0, c[wraps])
    at_pole = pole[faces]
    if at_pole.any():
        others = np.where(at_pole, np.nan, cu)
        mean = np.nanmean(np.where(at_pole.all(axis=1, keepdims=True), 0.0, others), axis=1)
        cu = np.where(at_pole, mean[:, None], cu)
    n = len(u)
    uvs = np.stack([u, v], axis=1)
    differs = (cu != u[faces]) | (cv != v[faces])      # corners that need another (u, v)
    if not differs.any():
        return np.arange(n), faces, uvs
    keys = np.stack([faces[differs], np.rint(cu[differs] * 2 ** 20),
                     np.rint(cv[differs] * 2 ** 20)], axis=1)
    keys, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    vertex = keys[:, 0].astype(np.int64)
    plain = np.zeros(n, bool)                          # vertices some corner uses as they are
    plain[faces[~differs]] = True
    first_of_vertex = np.ones(len(keys), bool)         # keys are sorted by vertex first
    first_of_vertex[1:] = vertex[1:] != vertex[:-1]
    reuse = first_of_vertex & ~plain[vertex]           # e.g. a pole: one copy keeps its index
    new_index = np.empty(len(keys), np.int64)
    new_index[reuse] = vertex[reuse]
    extra = np.flatnonzero(~reuse)
    new_index[extra] = n + np.arange(len(extra))
    source = np.concatenate([np.arange(n), vertex[extra]])
    uvs = np.concatenate([uvs, np.zeros((len(extra), 2))])
    uvs[new_index] = np.stack([cu[differs][first], cv[differs][first]], axis=1)
    new_faces = faces.copy()
    new_faces[differs] = new_index[inverse.reshape(-1)]
    return source, new_faces, uvs


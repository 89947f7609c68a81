"""Generated meshes for tests, demos and benchmarks (built with trimesh.creation).

Smooth primitives carry exact analytic vertex normals; ``cube`` and ``plane`` have one normal
per face (vertices are not shared between faces).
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
    """Latitude-longitude sphere with radial unit normals.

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
    return _smooth(tm.vertices, tm.faces, tm.vertices / radius, material, **kwargs)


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
    return _smooth(p, tm.faces, normals, material, **kwargs)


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
    return Mesh(pos, faces, normals=normals, material=material or Material(),
                name=kwargs.pop("name", "plane"), **kwargs)


def _smooth(positions, faces, normals, material, **kwargs) -> Mesh:
    normals = np.asarray(normals, dtype=np.float64)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return Mesh(np.asarray(positions, dtype=np.float64), np.asarray(faces), normals=normals,
                material=material or Material(), **kwargs)


def _faceted(tm, material, **kwargs) -> Mesh:
    p = np.asarray(tm.vertices, dtype=np.float64)[tm.faces].reshape(-1, 3)
    faces = np.arange(len(p)).reshape(-1, 3)
    normals = np.repeat(np.asarray(tm.face_normals, dtype=np.float64), 3, axis=0)
    return Mesh(p, faces, normals=normals, material=material or Material(), **kwargs)

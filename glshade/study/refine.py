"""Refinement levels of a scene's meshes: midpoint or Loop subdivision, or a primitive's own
levels (a function of the level).

Midpoint subdivision splits every triangle into four at its edge midpoints and gives each new
vertex the normalised mean of its edge's vertex normals (colours and tangents averaged too):
the surface and its Phong image stay as they are, and only Gouraud changes, which is the study
of how vertex lighting converges.  Loop subdivision moves the vertices too (the smooth limit
surface of a closed mesh; it shrinks a coarse mesh) and computes area-weighted normals again.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np

from glshade.model.mesh import Mesh
from glshade.model.scene import Scene

SUBDIVISIONS = ("midpoint", "loop")


def subdivide(mesh: Mesh, method: str = "midpoint") -> Mesh:
    """``mesh`` with each triangle split into four (``method`` "midpoint" or "loop", see the
    module docstring); material, model matrix and name kept."""
    import trimesh.remesh as remesh

    if method == "loop":
        positions, faces = remesh.subdivide_loop(mesh.positions, mesh.faces, iterations=1)
        return Mesh(positions, faces, material=mesh.material, model_matrix=mesh.model_matrix,
                    name=mesh.name)
    attributes = {"normals": mesh.normals}
    for name in ("colors", "tangents"):
        if getattr(mesh, name) is not None:
            attributes[name] = getattr(mesh, name)
    positions, faces, averaged = remesh.subdivide(mesh.positions, mesh.faces,
                                                  vertex_attributes=attributes)
    return Mesh(positions, faces, normals=averaged["normals"], colors=averaged.get("colors"),
                tangents=averaged.get("tangents"), material=mesh.material,
                model_matrix=mesh.model_matrix, name=mesh.name)


def scene_levels(scene: Scene | Callable[[int], Scene], levels, method: str = "midpoint"):
    """Yield (level, Scene) for each of ``levels`` (ascending, >= 0): ``scene``'s meshes
    subdivided ``level`` times; or, when ``scene`` is a function of the level (a primitive's
    own levels, e.g. ``lambda n: Scene(meshes=[icosphere(n)], ...)``), its scene."""
    if method not in SUBDIVISIONS:
        raise ValueError(f"subdivision: expected one of {', '.join(SUBDIVISIONS)}, got "
                         f"{method!r}")
    levels = sorted({int(n) for n in levels})
    if not levels or levels[0] < 0:
        raise ValueError(f"levels: expected levels >= 0, got {levels}")
    if callable(scene):
        for n in levels:
            yield n, scene(n)
        return
    current, at = scene, 0
    for n in levels:
        while at < n:
            current = current.replace(meshes=[subdivide(m, method) for m in current.meshes])
            at += 1
        yield n, current


def with_shininess(scene: Scene, ns: float) -> Scene:
    """``scene`` with every mesh's material shininess set to ``ns``."""
    return scene.replace(meshes=[_mesh_with(m, replace(m.material, shininess=float(ns)))
                                 for m in scene.meshes])


def _mesh_with(mesh: Mesh, material) -> Mesh:
    """``mesh`` with another material; its normals, already computed (creases split), are
    kept as given."""
    return replace(mesh, material=material, crease_angle=None)


def triangle_count(scene: Scene) -> int:
    """Triangles over all meshes."""
    return int(np.sum([m.triangle_count for m in scene.meshes]))

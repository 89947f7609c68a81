"""Tessellation ladders for the advisor: coarse-to-fine versions of one scene mesh.

A mesh recognised as an exact surface (a sphere -- an ellipsoid through its model matrix -- or
a glshade torus) is re-tessellated from that surface, so each rung has ray-cast ground truth;
any other mesh is refined by midpoint subdivision (vertex normals renormalised), where the
reference is per-fragment lighting of the same geometry.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from glshade.accuracy.exact import ExactSurface
from glshade.model.mesh import Mesh
from glshade.plan.transforms import translation

ICOSPHERE_LEVELS = tuple(range(8))
TORUS_SECTIONS = (6, 8, 12, 16, 24, 32, 48, 64, 96, 128, 192)
TOLERANCE = 1e-6


@dataclass(frozen=True)
class Rung:
    """One tessellation: a label ("icosphere level 4"), the mesh and its triangle count."""

    label: str
    mesh: Mesh

    @property
    def triangles(self) -> int:
        return len(self.mesh.faces)


def identify(mesh: Mesh) -> ExactSurface | None:
    """The exact surface ``mesh`` tessellates (vertices on it and normals equal to its
    normals, to 1e-6), or None."""
    c = mesh.origin
    p = mesh.positions - c
    n = mesh.normals
    assert n is not None  # Mesh computes them when none are given
    r = np.linalg.norm(p, axis=1)
    radius = float(r.mean())
    place = mesh.model_matrix @ translation(c)
    if radius > 0 and np.ptp(r) <= TOLERANCE * radius and \
            np.all(np.sum(n * p, axis=1) >= (1 - TOLERANCE) * r):
        return ExactSurface("sphere", radius=radius, model_matrix=place)
    nz = n[:, 2]
    if not np.any(nz):
        return None
    minor = float(np.sum(p[:, 2] * nz) / np.sum(nz * nz))
    ring = p - minor * n
    rho = np.hypot(ring[:, 0], ring[:, 1])
    major = float(rho.mean())
    if minor > 0 and major > minor and np.max(np.abs(ring[:, 2])) <= TOLERANCE * major \
            and np.ptp(rho) <= TOLERANCE * major:
        return ExactSurface("torus", major=major, minor=minor, model_matrix=place)
    return None


def ladder(mesh: Mesh, max_triangles: int = 400_000) -> tuple[ExactSurface | None, list]:
    """(surface or None, [Rung, ...] coarse to fine, at most ``max_triangles`` each)."""
    surface = identify(mesh)
    rungs = []
    if surface is not None:
        family, levels = (("icosphere", ICOSPHERE_LEVELS) if surface.kind == "sphere"
                          else ("torus", TORUS_SECTIONS))
        for level in levels:
            m = surface.tessellate(family, level, mesh.material, name=mesh.name)
            if len(m.faces) > max_triangles:
                break
            name = "level" if family == "icosphere" else "minor sections"
            rungs.append(Rung(f"{family} {name} {level}", m))
        return surface, rungs
    m, k = mesh, 0
    while len(m.faces) <= max_triangles:
        rungs.append(Rung("as given" if k == 0 else f"subdivided {k}x", m))
        m, k = subdivide(m), k + 1
    return None, rungs


def subdivide(mesh: Mesh) -> Mesh:
    """Midpoint subdivision (4 triangles per triangle); normals and colours averaged, normals
    renormalised; same material and model matrix."""
    import trimesh

    attrs = {"normals": mesh.normals}
    if mesh.colors is not None:
        attrs["colors"] = mesh.colors
    v, f, a = trimesh.remesh.subdivide(mesh.positions, mesh.faces, vertex_attributes=attrs)
    normals = a["normals"] / np.maximum(np.linalg.norm(a["normals"], axis=1, keepdims=True),
                                        1e-300)
    return Mesh(v, f, normals=normals, colors=a.get("colors"), material=mesh.material,
                model_matrix=mesh.model_matrix, name=mesh.name)

"""Warnings instead of silence: why a frame covers nothing, and lights that light nothing.

Both backends call these with the same draw plan, so GL and the reference say the same thing.
Each warning is a :class:`glshade.RenderWarning`, one line that names the mesh or light and a
fix.
"""
from __future__ import annotations

import warnings

import numpy as np

from glshade.model.errors import RenderWarning
from glshade.model.lights import SpotLight
from glshade.model.scene import Scene
from glshade.plan.culling import cone_misses
from glshade.plan.transforms import mesh_transform

FIT_HINT = "frame it with camera = \"fit\" (gs.Camera.fit(scene.meshes))"


def warn_lighting(scene: Scene, lit: list[tuple]) -> None:
    """Warn when the scene has no lights, a spot cone misses every mesh, or no light reaches
    any mesh. ``lit``: per drawn mesh, the lights the plan kept for it."""
    if not scene.lights:
        warnings.warn("the scene has no lights: meshes show only ambient and emissive terms "
                      "(flat silhouettes); add a [[lights]] table or pass lights=",
                      RenderWarning, stacklevel=4)
        return
    spheres = [m.bounding_sphere for m in scene.meshes]
    missed = []
    for i, light in enumerate(scene.lights):
        if isinstance(light, SpotLight) and all(cone_misses(light, c, r) for c, r in spheres):
            missed.append(i)
            warnings.warn(f"lights[{i}]: the spot light's cone (cutoff {light.cutoff:g}°, "
                          f"direction {_vec(light.direction)}) misses every mesh; aim it at the "
                          f"mesh: direction = target - position, e.g. "
                          f"{_vec(_aim(light, spheres[0][0]))}", RenderWarning, stacklevel=4)
    if lit and not any(lit) and len(missed) < len(scene.lights):
        warnings.warn(f"none of the scene's {len(scene.lights)} lights reaches a drawn mesh "
                      "(too weak, too far, or aimed away): the image shows only ambient and "
                      "emissive terms", RenderWarning, stacklevel=4)


def warn_empty(scene: Scene, plan, size) -> None:
    """Warn that the frame covers no pixel, saying why (see :func:`why_empty`)."""
    warnings.warn(f"the frame covers no pixels: {why_empty(scene, plan, size)}",
                  RenderWarning, stacklevel=4)


def why_empty(scene: Scene, plan, size) -> str:
    """Why a frame of ``plan`` covers no pixel: behind the camera, outside the frustum,
    culled, zero size, or between pixel centres; one reason per mesh, joined."""
    drawn = {d.index: d for d in plan.draws}
    reasons = []
    for index, mesh in enumerate(scene.meshes):
        draw = drawn.get(index)
        reasons.append(f"{mesh.name}: " + (_outside(scene, mesh, size) if draw is None
                                           else _not_covering(draw, size)))
    return "; ".join(reasons)


def _outside(scene: Scene, mesh, size) -> str:
    clip = _clip_corners(mesh, mesh_transform(mesh, scene.camera, size[0] / size[1]).mvp)
    if scene.camera.projection == "perspective" and np.all(clip[:, 3] <= 0):
        return f"behind the camera; {FIT_HINT}"
    return f"outside the view frustum; {FIT_HINT}"


def _not_covering(draw, size) -> str:
    mesh = draw.mesh
    if not np.any(mesh.face_normals):
        return "zero size (every face has zero area)"
    clip = _clip_corners(mesh, draw.transform.mvp)
    if np.all(clip[:, 3] > 0):
        ndc = clip[:, :2] / clip[:, 3:]
        extent = (ndc.max(axis=0) - ndc.min(axis=0)) * np.asarray(size) / 2
        if extent.max() < 1:
            return (f"zero size (it projects to {extent[0]:.2g} x {extent[1]:.2g} px); move "
                    f"the camera closer or {FIT_HINT}")
    if draw.cull != "none":
        return f"culled (cull={draw.cull!r} removed every face the camera sees); use cull='none'"
    return "its triangles fall between pixel centres (too thin or too small)"


def _clip_corners(mesh, mvp: np.ndarray) -> np.ndarray:
    return np.hstack([mesh.local_corners, np.ones((8, 1))]) @ mvp.T


def _aim(light: SpotLight, centre) -> np.ndarray:
    d = np.asarray(centre) - np.asarray(light.position)
    return d / max(np.linalg.norm(d), 1e-300)


def _vec(x) -> str:
    return "(" + ", ".join(f"{float(c):.3g}" for c in x) + ")"

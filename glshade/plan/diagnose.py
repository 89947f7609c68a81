"""Warnings instead of silence: why a frame covers nothing, and lights that light nothing.

Both backends call these with the same draw plan, so GL and the reference say the same thing.
Each warning is a :class:`glshade.RenderWarning`, one line that names the mesh or light and a
fix.
"""
from __future__ import annotations

import numpy as np

from glshade.model.errors import RenderWarning, warn_at_caller
from glshade.model.lights import SpotLight
from glshade.model.scene import Scene
from glshade.plan.culling import cone_misses
from glshade.plan.transforms import mesh_transform

FIT_HINT = "frame it with camera = \"fit\" (gs.Camera.fit(scene.meshes))"


def warn_lighting(scene: Scene, lit: list[tuple]) -> None:
    """Warn when the scene has no lights, a spot cone misses every mesh, or no light reaches
    any mesh. ``lit``: per drawn mesh, the lights the plan kept for it."""
    if not scene.lights:
        warn_at_caller("the scene has no lights: meshes show only ambient and emissive terms "
                       "(flat silhouettes); add a [[lights]] table or pass lights=",
                       RenderWarning)
        return
    spheres = [m.bounding_sphere for m in scene.meshes]
    missed = []
    for i, light in enumerate(scene.lights):
        if isinstance(light, SpotLight) and all(cone_misses(light, c, r) for c, r in spheres):
            missed.append(i)
            warn_at_caller(f"lights[{i}]: the spot light's cone (cutoff {light.cutoff:g}°, "
                           f"direction {_vec(light.direction)}) misses every mesh; aim it at the "
                           f"mesh: direction = target - position, e.g. "
                           f"{_vec(_aim(light, spheres[0][0]))}", RenderWarning)
    if lit and not any(lit) and len(missed) < len(scene.lights):
        warn_at_caller(f"none of the scene's {len(scene.lights)} lights reaches a drawn mesh "
                       "(too weak, too far, or aimed away): the image shows only ambient and "
                       "emissive terms", RenderWarning)


def warn_empty(scene: Scene, plan, size) -> None:
    """Warn that the frame covers no pixel, saying why (see :func:`why_empty`)."""
    warn_at_caller(f"the frame covers no pixels: {why_empty(scene, plan, size)}",
                   RenderWarning)


def why_empty(scene: Scene, plan, size) -> str:
    """Why a frame of ``plan`` covers no pixel: behind the camera, outside the frustum,
    culled, zero size, or between pixel centres; one reason per mesh, joined."""
    drawn = {d.index: d for d in plan.draws}
    reasons = []
    for index, mesh in enumerate(scene.meshes):
        draw = drawn.get(index)
        reasons.append(f"{mesh.name}: " + (_outside(scene, mesh, size) if draw is None
                                           else _not_covering(draw, size, scene.camera)))
    return "; ".join(reasons)


def _outside(scene: Scene, mesh, size) -> str:
    transform = mesh_transform(mesh, scene.camera, size[0] / size[1])
    clipped = _depth_clipped(mesh, transform, scene.camera)
    if clipped:
        return clipped
    clip = _clip_corners(mesh, transform.mvp)
    if scene.camera.projection == "perspective" and np.all(clip[:, 3] <= 0):
        return f"behind the camera; {FIT_HINT}"
    return f"outside the view frustum; {FIT_HINT}"


def _not_covering(draw, size, camera) -> str:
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
    clipped = _depth_clipped(mesh, draw.transform, camera)
    if clipped:
        return clipped
    return "its triangles fall between pixel centres (too thin or too small)"


def _depth_clipped(mesh, transform, camera) -> str:
    """Why ``mesh`` draws nothing when its vertices in front of the camera and inside the
    view's sides all lie beyond ``far`` or nearer than ``near`` (a mesh around the camera, a
    sky sphere larger than far); "" when that is not the case.  ``transform``: its
    :class:`~glshade.plan.transforms.MeshTransform` for this camera."""
    clip = np.hstack([mesh.positions - mesh.origin, np.ones((len(mesh.positions), 1))]) \
        @ transform.mvp.T
    w = clip[:, 3]
    inside = (w > 0) & np.all(np.abs(clip[:, :2]) <= w[:, None], axis=1) \
        if camera.projection == "perspective" else np.all(np.abs(clip[:, :2]) <= 1, axis=1)
    if not inside.any():
        return ""
    eye = np.asarray(camera.eye)
    forward = np.asarray(camera.target) - eye
    forward /= np.linalg.norm(forward)
    world = (mesh.positions[inside] @ mesh.model_matrix[:3, :3].T + mesh.model_matrix[:3, 3])
    along = (world - eye) @ forward                   # distance along the view axis
    if along.min() > camera.far:
        return (f"every part of it in view lies beyond the far plane (far={camera.far:g}; "
                f"the nearest is at {along.min():.3g} along the view, the farthest "
                f"{along.max():.3g}): raise camera.far above {along.max():.3g}, or "
                f"{FIT_HINT}")
    if along.max() < camera.near:
        return (f"every part of it in view lies nearer than the near plane (near="
                f"{camera.near:g}; the farthest is at {along.max():.3g} along the view): "
                f"lower camera.near below {along.min():.3g} or move the camera back, or "
                f"{FIT_HINT}")
    return ""


def _clip_corners(mesh, mvp: np.ndarray) -> np.ndarray:
    return np.hstack([mesh.local_corners, np.ones((8, 1))]) @ mvp.T


def _aim(light: SpotLight, centre) -> np.ndarray:
    d = np.asarray(centre) - np.asarray(light.position)
    return d / max(np.linalg.norm(d), 1e-300)


def _vec(x) -> str:
    return "(" + ", ".join(f"{float(c):.3g}" for c in x) + ")"

"""What each frame draws: one :class:`MeshDraw` per visible mesh, shared by both backends.

Planning decides, per mesh, the lights that can reach it, whether it is inside the view
frustum, which faces to cull and the variant key -- so the NumPy reference takes exactly the
skips the GL backend takes, and a wrong skip shows up as a difference between them.
"""
from __future__ import annotations

import weakref
from dataclasses import dataclass, replace

import numpy as np

from glshade.model.errors import RenderWarning, warn_at_caller
from glshade.model.lights import DirectionalLight, Light, PointLight, SpotLight
from glshade.model.mesh import Mesh
from glshade.model.scene import Scene
from glshade.plan.culling import face_culling, lights_for, outside_frustum
from glshade.plan.diagnose import warn_lighting
from glshade.plan.lightset import LightSet, pack_lights
from glshade.plan.options import RenderOptions
from glshade.plan.tiles import TileLists, tile_draw
from glshade.plan.transforms import MeshTransform, depth_step, mesh_transform
from glshade.plan.variant import VariantKey, variant_key

GENERAL_LIGHT_COUNT = 8   # lights per type compiled into the unspecialised program
Z_FIGHT_RELATIVE = 1e-3   # warn when the depth buffer cannot resolve 0.1 % of the distance


class DepthWarning(RenderWarning):
    """The camera's near/far make the depth buffer too coarse for the scene (z-fighting)."""


@dataclass(frozen=True)
class MeshDraw:
    """One mesh's draw: matrices, lights (eye-relative), variant key, face culling."""

    index: int
    mesh: Mesh
    transform: MeshTransform
    key: VariantKey
    lights: LightSet
    cull: str            # "none" | "back" | "front"
    faces: np.ndarray | None = None   # shading="adaptive": the mesh's face indices this draw
    #                                   covers (the vertex-lit or the fragment-lit part)
    tiles: TileLists | None = None    # key.tiled: the point / spot lights of each screen tile


@dataclass(frozen=True)
class DrawPlan:
    draws: tuple[MeshDraw, ...]
    culling: tuple[str, ...]   # per scene mesh: "none" | "back" | "front" | "outside frustum",
    #                            with the reason in parentheses when "auto" did not cull
    choices: tuple[str, ...] = ()   # shading="auto" / "adaptive": per drawn mesh, what and why
    split: tuple[tuple[int, int], ...] = ()   # shading="adaptive": per drawn mesh, (vertex-lit,
    #                                           fragment-lit) triangle counts
    light_lists: tuple = ()   # per tiled draw, its glshade.plan.tiles.TileStats


def plan_draws(scene: Scene, size: tuple[int, int],
               options: RenderOptions | None = None) -> DrawPlan:
    """Plan a frame of ``size`` (width, height) pixels as ``options`` say (default: the
    defaults of :class:`RenderOptions`).  ``specialize=False`` compiles every feature in and
    pads each light type to GENERAL_LIGHT_COUNT with zero-intensity lights (the 'general
    program', for comparison).  ``shading="auto"`` picks per mesh (see :func:`auto_shading`)
    within ``max_error`` levels; ``shading="adaptive"`` splits each mesh into a vertex-lit and a
    fragment-lit draw per triangle (see :func:`adaptive_draws`).  ``light_lists`` ("auto" |
    "tiled" | "all"): whether fragment-lit draws sum only their screen tile's lights (see
    glshade.plan.tiles.tile_draw)."""
    options = options or RenderOptions()
    shading, max_error, specialize = options.shading, options.max_error, options.specialize
    aspect = size[0] / size[1]
    draws: list[MeshDraw] = []
    culling: list[str] = []
    choices: list[str] = []
    lit: list[tuple[Light, ...]] = []
    split: list[tuple[int, int]] = []
    for index, mesh in enumerate(scene.meshes):
        tr = mesh_transform(mesh, scene.camera, aspect)
        if outside_frustum(tr.mvp, mesh):
            culling.append("outside frustum")
            continue
        reaching = lights_for(scene, mesh, options.light_threshold)
        lit.append(reaching)
        lights = tuple(reaching if specialize else scene.lights)
        mesh_shading: str = "gouraud" if shading == "adaptive" else shading
        if shading == "auto":
            mesh_shading, why = auto_shading(scene, mesh, lights, max_error)
            choices.append(f"{mesh_shading}: {why}")
        key = variant_key(scene, mesh, mesh_shading, lights)
        if not specialize:
            lights = lights + _padding(lights)
            key = replace(variant_key(scene, mesh, mesh_shading, lights), attenuated=True,
                          ranged=True, specular=True, emissive=True, vertex_colors=True)
        _warn_depth(scene, mesh)
        faces, why = face_culling(scene, mesh, options.cull)
        culling.append(f"{faces} ({why})" if why else faces)
        draw = MeshDraw(index, mesh, tr, key, pack_lights(scene, lights), faces)
        if shading == "adaptive":
            parts, why = adaptive_draws(scene, draw, max_error)
            draws += parts
            choices.append(why)
            vertex_lit, fragment_lit = (0 if p is None else len(p) for p in _parts(parts))
            split.append((vertex_lit, fragment_lit))
        else:
            draws.append(draw)
    warn_lighting(scene, lit)
    tiled = [tile_draw(d, scene.camera, size, options.light_lists) for d in draws]
    return DrawPlan(tuple(d for d, _ in tiled), tuple(culling), tuple(choices), tuple(split),
                    tuple(stats for _, stats in tiled if stats is not None))


def adaptive_draws(scene: Scene, draw: MeshDraw, max_error: float) -> tuple[list, str]:
    """The vertex-lit and fragment-lit draws of one mesh (either may be absent) and a one-line
    account: each triangle goes vertex-lit where glshade.plan.adaptive bounds |Gouraud -
    Phong| over it within ``max_error`` levels.  ``draw`` is the mesh's Gouraud draw."""
    from glshade.plan.adaptive import needs_fragments

    if draw.mesh.material.normal_map is not None:   # only per-fragment lighting sees it
        fragment = np.ones(len(draw.mesh.faces), dtype=bool)
    else:
        fragment = needs_fragments(draw, max_error)
    phong = replace(draw, key=replace(draw.key, shading="phong"))
    parts = [replace(d, faces=np.flatnonzero(mask)) for d, mask in
             ((draw, ~fragment), (phong, fragment)) if mask.any()]
    n = len(fragment)
    why = (f"adaptive: {n - int(fragment.sum())} of {n} triangles vertex-lit, "
           f"{int(fragment.sum())} fragment-lit (bound of |Gouraud - Phong| <= {max_error:g} "
           f"levels)")
    return parts, why


def _parts(parts) -> tuple:
    """(vertex-lit faces or None, fragment-lit faces or None) of one mesh's adaptive draws."""
    by = {d.key.shading: d.faces for d in parts}
    return by.get("gouraud"), by.get("phong")


def auto_shading(scene: Scene, mesh, lights, max_error: float) -> tuple[str, str]:
    """(shading, reason) for ``shading="auto"``: flat where lighting is constant over each
    face, Gouraud where the edge-angle rule (glshade.plan.gouraud_rule; docs/design.md)
    predicts it within ``max_error`` levels of per-fragment lighting, Phong otherwise."""
    from glshade.plan.gouraud_rule import lighting_terms, required_edge_angle

    if mesh.material.normal_map is not None and lights:
        return "phong", "normal map: only per-fragment lighting sees it"
    if _constant_per_face(scene, mesh, lights):
        return "flat", "lighting is constant over each face (face normals, no specular or " \
                       "local lights, no vertex colours): flat is exact and cheapest"
    if mesh.material.brdf is not None and lights:
        return "phong", "tabulated BRDF: the edge-angle rule is derived for Phong / Blinn " \
                        "lobes only, so light every fragment"
    if scene.specular_model == "cook-torrance" and _specular_lit(mesh, lights):
        return "phong", "Cook-Torrance highlight: the edge-angle rule is derived for Phong / " \
                        "Blinn lobes only, so light every fragment"
    limit, why = required_edge_angle(lighting_terms(scene.replace(lights=lights), mesh),
                                     "gouraud", max_error)
    worst = _max_edge_angle(mesh)
    if worst <= limit:
        return "gouraud", f"largest edge angle {worst:.2f} deg is within the rule ({why})"
    return "phong", f"largest edge angle {worst:.2f} deg exceeds the rule ({why})"


def _constant_per_face(scene: Scene, mesh, lights) -> bool:
    if mesh.has_vertex_colors or mesh.material.brdf is not None or \
            any(not isinstance(x, DirectionalLight) for x in lights):
        return False
    if _specular_lit(mesh, lights):
        return False
    corner_normals = mesh.normals[mesh.faces]               # (F, 3, 3)
    return bool(np.allclose(corner_normals, mesh.face_normals[:, None, :], atol=1e-9))


def _specular_lit(mesh, lights) -> bool:
    """The mesh has a specular term and some light shines (the key's ``specular``)."""
    return bool(lights) and any(mesh.material.specular) and \
        any(any(x.intensity) for x in lights)


_EDGE_ANGLES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _max_edge_angle(mesh) -> float:
    """Largest angle (degrees) between vertex normals along an edge, cached per mesh."""
    from glshade.plan.gouraud_rule import edge_angles

    if mesh not in _EDGE_ANGLES:
        _EDGE_ANGLES[mesh] = float(edge_angles(mesh).max())
    return _EDGE_ANGLES[mesh]


def _padding(lights) -> tuple:
    """Zero-intensity lights bringing each type up to GENERAL_LIGHT_COUNT."""
    dark = {DirectionalLight: DirectionalLight(intensity=0.0),
            PointLight: PointLight(intensity=0.0),
            SpotLight: SpotLight(intensity=0.0, cutoff=90.0, exponent=0.0)}
    out = []
    for kind, light in dark.items():
        have = sum(type(x) is kind for x in lights)
        out += [light] * max(GENERAL_LIGHT_COUNT - have, 0)
    return tuple(out)


def _warn_depth(scene: Scene, mesh) -> None:
    cam = scene.camera
    centre, radius = mesh.bounding_sphere
    forward = np.asarray(cam.target) - np.asarray(cam.eye)
    z = float(np.dot(centre - np.asarray(cam.eye), forward / np.linalg.norm(forward))) + radius
    z = min(max(z, cam.near), cam.far)
    step = depth_step(cam, z)
    if step > Z_FIGHT_RELATIVE * z:
        buffer, fix = ("float32 (reversed-Z)", "") if cam.depth == "reversed" else \
            ("24-bit", ", or use reversed-Z: Camera(depth=\"reversed\")")
        warn_at_caller(f"camera near={cam.near:g}, far={cam.far:g}: at distance {z:g} the "
                       f"{buffer} depth buffer resolves only {step:.3g} world units, so surfaces "
                       f"of {mesh.name} closer than that will z-fight; raise near (depth "
                       f"precision grows with near, not with far){fix}", DepthWarning)

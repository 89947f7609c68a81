"""Skipping what a scene doesn't need: lights that cannot reach a mesh, meshes outside the view
frustum, and back faces of closed meshes.  Both backends call these same functions, so the
reference checks every skip the GL backend takes.
"""
from __future__ import annotations

import math

import numpy as np

from glshade.lighting import CT_NV_MIN
from glshade.model.errors import RenderWarning, warn_at_caller
from glshade.model.lights import DirectionalLight, Light, SpotLight
from glshade.model.scene import Scene

CULL_MODES = ("auto", "none", "back", "front")
# A light is dropped for a mesh only when it cannot add this many 8-bit levels anywhere on the
# mesh's bounding sphere: then at most ~this fraction of pixels can round differently, inside
# the accuracy targets' budget (docs/design.md) of 0.05 % of interior pixels at 1 level.
LIGHT_THRESHOLD_LEVELS = 5e-4


def beckmann_peak(roughness: float) -> float:
    """max over angles a of exp(-tan^2(a)/m^2) / (m^2 cos^4(a)) (pi times Beckmann D): with
    u = tan^2, (1 + u)^2 exp(-u/m^2) / m^2 peaks at u = 0 (1/m^2) for m^2 <= 1/2, else at
    u = 2m^2 - 1 (4 m^2 exp(1/m^2 - 2))."""
    m2 = roughness * roughness
    return 1.0 / m2 if m2 <= 0.5 else 4.0 * m2 * math.exp(1.0 / m2 - 2.0)


def specular_peak(material, model: str) -> float:
    """Supremum of S over all unit N, L, V: 1 for phong / blinn (pow of a base <= 1); for
    cook-torrance F*D*G/(4 N.V) with F <= 1, G <= 1 and N.V >= CT_NV_MIN, i.e.
    beckmann_peak(m) / (4 * 1e-4).  For m <= 1/sqrt(2) it is attained at grazing mirror
    incidence (H = N, N.L = N.V -> 0, where G = 1); above, an over-estimate."""
    if model != "cook-torrance":
        return 1.0
    return beckmann_peak(material.roughness) / (4.0 * CT_NV_MIN)


def light_bound(light: Light, mesh, centre: np.ndarray, radius: float,
                model: str = "phong") -> float:
    """Upper bound of the light's contribution to the mesh, in linear intensity units, for
    the scene's specular ``model``; exactly 0 for a ranged light whose range sphere cannot
    reach the mesh's bounding sphere (the window is 0 from d = range on, and <= 1 inside)."""
    peak_intensity = max(light.intensity)
    if peak_intensity == 0.0:
        return 0.0
    m = mesh.material
    c_max = float(mesh.colors.max()) if mesh.has_vertex_colors else 1.0
    if m.brdf is not None:       # pi * f * cos(theta_i) <= pi * max f
        reflect = math.pi * m.brdf.peak * c_max
    else:
        s_max = specular_peak(m, model) if any(m.specular) else 0.0
        reflect = max(kd * c_max + ks * s_max for kd, ks in zip(m.diffuse, m.specular, strict=True))
    if isinstance(light, DirectionalLight):
        return peak_intensity * reflect
    to_centre = centre - np.asarray(light.position)
    dist = float(np.linalg.norm(to_centre))
    if light.range is not None and dist - radius >= light.range:
        return 0.0                          # the range sphere misses the bounding sphere
    if isinstance(light, SpotLight) and cone_misses(light, centre, radius):
        return 0.0
    d = max(dist - radius, 0.0)
    a, b, c = light.attenuation
    denom = a + b * d + c * d * d
    return math.inf if denom <= 0 else peak_intensity * reflect / denom


def cone_misses(light: SpotLight, centre: np.ndarray, radius: float) -> bool:
    """True if the spot light's cone misses the sphere (centre (3,), radius) entirely."""
    to_centre = np.asarray(centre) - np.asarray(light.position)
    dist = float(np.linalg.norm(to_centre))
    if dist <= radius:
        return False
    axis_angle = math.acos(np.clip(np.dot(to_centre / dist, light.direction), -1.0, 1.0))
    return axis_angle - math.asin(min(radius / dist, 1.0)) > math.radians(light.cutoff)


def lights_for(scene: Scene, mesh, threshold_levels: float = LIGHT_THRESHOLD_LEVELS) -> tuple:
    """The scene's lights that can change the mesh's pixels by >= ``threshold_levels``."""
    centre, radius = mesh.bounding_sphere
    limit = threshold_levels / 255.0
    return tuple(light for light in scene.lights
                 if light_bound(light, mesh, centre, radius, scene.specular_model) >= limit)


def outside_frustum(mvp: np.ndarray, mesh) -> bool:
    """True if the mesh's bounding box lies entirely beyond one clip plane."""
    clip = np.hstack([mesh.local_corners, np.ones((8, 1))]) @ mvp.T
    w = clip[:, 3]
    for axis in range(3):
        if np.all(clip[:, axis] > w) or np.all(clip[:, axis] < -w):
            return True
    return False


def face_culling(scene: Scene, mesh, mode: str) -> tuple[str, str]:
    """("none" | "back" | "front", why) for one mesh.  "auto" culls back faces only where that
    cannot change the image: a closed, outward-wound mesh, one-sided lighting, wholly beyond
    the near plane (so the camera never sees its inside); otherwise it says why not."""
    if mode != "auto":
        if mode in ("back", "front") and not mesh.is_closed:
            warn_at_caller(f"{mesh.name}: cull={mode!r} on a mesh that is not closed "
                           f"({mesh.closed_note}); culling may open holes", RenderWarning)
        return mode, ""
    if not mesh.is_closed:
        return "none", f"mesh {mesh.closed_note}"
    if scene.two_sided or mesh.two_sided:
        return "none", "two-sided lighting shows back faces"
    cam = scene.camera
    forward = np.asarray(cam.target) - np.asarray(cam.eye)
    forward /= np.linalg.norm(forward)
    # the box's nearest corner along the view axis (a fitted camera's near plane hugs it)
    if float(((mesh.world_corners - np.asarray(cam.eye)) @ forward).min()) <= cam.near:
        return "none", "the near plane may cut the mesh open"
    return "back", ""

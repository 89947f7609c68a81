"""The Gouraud-enough rule: how fine a mesh must be for per-vertex lighting to stay within a
budget of per-fragment (Phong) lighting.  One small module so that the benchmark, the advisor
and a later ``shading="auto"`` share one definition.

Theory (research accuracy.md section 2.2, goals G8/G9).  Linear interpolation of a smooth
function errs by O(h^2); the Phong lobe cos^ns(a) has curvature ns, and the reflection vector
turns k times as fast as the normal (k = 2 for R.V, 1 for N.H).  A highlight peak at the
centroid of an equilateral triangle of edge angle e loses ks * ns * (k e / sqrt 3)^2 / 2, so
staying within E levels (E / 255 of full scale) needs

    e <= (1 / k) * sqrt(6 E / (255 ks ns))   [rad]   = 7.0 deg * sqrt(0.4 / ks) / sqrt(ns)
                                                        (R.V, E = 1), 13.9 deg ... (N.H).

The Lambert term max(N.L, 0) has a kink at the terminator: there Gouraud is only O(h), measured
0.66 level per degree of edge angle at kd = 0.55, so E levels need e <= 1.5 deg * (0.55 / kd) * E.
Flat shading is O(h) everywhere: error ~ G e / sqrt 3 with G the largest slope of the shading
with respect to the normal angle (kd + ks k sqrt(ns) e^-1/2), an estimate checked by the sweep.
Edge angle = angle between the unit world-space vertex normals at the two ends of a mesh edge.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from glshade.lighting import falloff, safe_normalize, spot_factor
from glshade.plan.lightset import pack_lights
from glshade.plan.transforms import mesh_transform

LEVEL = 1.0 / 255.0
TERMINATOR_LEVELS_PER_DEG = 0.66     # measured at kd = 0.55 (accuracy.md section 2.3)
TERMINATOR_KD = 0.55


def specular_edge_angle(ns: float, ks: float, model: str = "phong",
                        max_error: float = 1.0) -> float:
    """Largest edge angle (degrees) at which Gouraud's highlight stays within ``max_error``
    levels of Phong's; inf when there is no highlight (ks == 0 or ns == 0)."""
    if ks <= 0 or ns <= 0:
        return math.inf
    k = 2.0 if model == "phong" else 1.0
    return math.degrees(math.sqrt(6.0 * max_error * LEVEL / (ks * ns)) / k)


def terminator_edge_angle(kd: float, max_error: float = 1.0) -> float:
    """Largest edge angle (degrees) for Gouraud within ``max_error`` levels on triangles that
    cross the terminator N.L = 0 (1.5 deg at kd = 0.55, E = 1); inf when kd == 0."""
    if kd <= 0:
        return math.inf
    return max_error / (TERMINATOR_LEVELS_PER_DEG * kd / TERMINATOR_KD)


def flat_edge_angle(ns: float, ks: float, kd: float, model: str = "phong",
                    max_error: float = 1.0) -> float:
    """Estimated largest edge angle (degrees) for flat shading within ``max_error`` levels."""
    k = 2.0 if model == "phong" else 1.0
    slope = kd + (ks * k * math.sqrt(ns) * math.exp(-0.5) if ns > 0 else 0.0)
    if slope <= 0:
        return math.inf
    return math.degrees(math.sqrt(3.0) * max_error * LEVEL / slope)


def edge_angles(mesh) -> np.ndarray:
    """(E,) degrees between the world-space unit vertex normals of every unique mesh edge."""
    normal_matrix = np.linalg.inv(mesh.model_matrix[:3, :3]).T
    n = safe_normalize(mesh.normals @ normal_matrix.T)
    f = mesh.faces
    edges = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
    edges = np.unique(edges, axis=0)
    cos = np.clip(np.sum(n[edges[:, 0]] * n[edges[:, 1]], axis=1), -1.0, 1.0)
    return np.degrees(np.arccos(cos))


@dataclass(frozen=True)
class LightingTerms:
    """What the rule needs from a mesh in its scene.

    ns, model: shininess and specular model.  ks, kd: largest per-channel ks*Il*att*spot and
    kd*Il*att*spot over lights and the mesh's vertices (the highlight and diffuse weights).
    terminator_visible: some light's terminator N.L = 0 crosses the front-facing vertices.
    backlit_jump: largest specular step (levels) at a visible terminator, ks*max(-L.V,0)^ns:
    a discontinuity that no tessellation removes.
    """

    ns: float
    model: str
    ks: float
    kd: float
    terminator_visible: bool
    backlit_jump: float


def lighting_terms(scene, mesh) -> LightingTerms:
    """Evaluate :class:`LightingTerms` for ``mesh`` of ``scene`` at its vertices."""
    tr = mesh_transform(mesh, scene.camera, 1.0)
    P = (mesh.positions - mesh.origin) @ tr.model_rel[:3, :3].T + tr.model_rel[:3, 3]
    N = safe_normalize(mesh.normals @ tr.normal_matrix.T)
    V = safe_normalize(-P)
    front = np.sum(N * V, axis=1) > 0
    m = mesh.material
    ks_w = kd_w = jump = 0.0
    visible = False
    for L, weight in _light_directions(scene, P):
        nl = np.sum(N * L, axis=1)
        w = weight[front] if front.any() else np.zeros(1)
        ks_w = max(ks_w, float(np.max(w, initial=0.0)) * max(m.specular))
        kd_w = max(kd_w, float(np.max(w, initial=0.0)) * max(m.diffuse))
        lit, dark = front & (nl > 0), front & (nl <= 0)
        if lit.any() and dark.any():
            visible = True
            lv = np.maximum(-np.sum(L * V, axis=1)[lit], 0.0)
            s = lv ** m.shininess if m.shininess > 0 else np.ones_like(lv)
            jump = max(jump, 255.0 * float(np.max(s * weight[lit])) * max(m.specular))
    return LightingTerms(m.shininess, scene.specular_model, ks_w, kd_w, visible, jump)


def _light_directions(scene, P):
    """Per light: unit L toward it at each point (V, 3) and the weight max(Il) * att * spot."""
    lights = pack_lights(scene)
    for L, inten in zip(lights.dir_L, lights.dir_I, strict=True):
        yield np.broadcast_to(L, P.shape), np.full(len(P), inten.max())
    for pos, inten, att, r in zip(lights.point_pos, lights.point_I, lights.point_att,
                                  lights.point_range, strict=True):
        Lv = pos - P
        yield safe_normalize(Lv), inten.max() * falloff(att, r, Lv) * np.ones(len(P))
    for i, pos in enumerate(lights.spot_pos):
        Lv = pos - P
        L = safe_normalize(Lv)
        w = falloff(lights.spot_att[i], lights.spot_range[i], Lv) * spot_factor(
            L, lights.spot_dir[i], lights.spot_cos[i], lights.spot_exp[i])
        yield L, lights.spot_I[i].max() * w


def required_edge_angle(terms: LightingTerms, shading: str, max_error: float = 1.0):
    """(degrees, reason): the largest edge angle ``shading`` tolerates for ``max_error``
    levels of error against per-fragment lighting ("phong" tolerates any: inf)."""
    if shading == "phong":
        return math.inf, "per-fragment lighting: no edge-angle limit from interpolation"
    if shading == "flat":
        e = flat_edge_angle(terms.ns, terms.ks, terms.kd, terms.model, max_error)
        return e, f"flat: one normal per face, O(h) error; needs <= {e:.2f} deg"
    spec = specular_edge_angle(terms.ns, terms.ks, terms.model, max_error)
    term = terminator_edge_angle(terms.kd, max_error) if terms.terminator_visible else math.inf
    if terms.backlit_jump > max_error:
        return 0.0, (f"a back-lit terminator is in view: the specular term jumps by "
                     f"{terms.backlit_jump:.1f} levels there, which no tessellation removes")
    if spec <= term:
        dot = "R.V" if terms.model == "phong" else "N.H"
        return spec, (f"highlight ({dot}, ns {terms.ns:g}, ks {terms.ks:.2f}): "
                      f"needs <= {spec:.2f} deg")
    return term, f"visible terminator (kd {terms.kd:.2f}): O(h) kink, needs <= {term:.2f} deg"


def gouraud_enough(scene, mesh, max_error: float = 1.0) -> bool:
    """True if Gouraud is predicted within ``max_error`` levels of Phong for ``mesh``."""
    limit, _ = required_edge_angle(lighting_terms(scene, mesh), "gouraud", max_error)
    return float(edge_angles(mesh).max()) <= limit

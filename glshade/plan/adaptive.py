"""``shading="adaptive"``: each triangle drawn vertex-lit (Gouraud) where a conservative bound
of |Gouraud - Phong| over it stays within ``max_error`` levels, fragment-lit (Phong) elsewhere.

The bound (glshade.plan.adaptive_bound) sums, over the lights that reach the mesh, the
interpolation error of each light's term: its smooth part from second-derivative bounds (edge
angles, distance to every highlight peak R = V or N = H, attenuation, spot and range windows)
and, where the terminator, a spot cone's edge or a pow kink may cross the triangle, the light's
whole range.  Both backends draw the same split from the shared plan, so GL-vs-reference checks
it; the GL backend draws the two parts as two index ranges of one vertex buffer.
"""
from __future__ import annotations

import weakref

import numpy as np

from glshade.lighting import safe_normalize
from glshade.plan import adaptive_bound as ab
from glshade.plan.culling import specular_peak

LEVEL = 1.0 / 255.0
FLOAT_MARGIN = 1e-4   # intensity kept back from the budget for float32 evaluation (0.03 level)


def error_bound(draw, budget: float = np.inf) -> np.ndarray:
    """(F,) upper bound of |Gouraud - Phong| over each triangle of ``draw`` (a MeshDraw whose
    lights are those reaching the mesh), in linear intensity units; inf where the bound does
    not apply (degenerate triangles).  With a finite ``budget``, a triangle whose bound has
    passed it is not bounded further (it is fragment-lit anyway): some lower bound > budget
    is returned for it, which saves most of the work with many lights."""
    mesh, tr, key = draw.mesh, draw.transform, draw.key
    local = mesh.positions - mesh.origin
    P = (local @ tr.model_rel[:3, :3].T + tr.model_rel[:3, 3])[mesh.faces]
    N = safe_normalize(mesh.normals @ tr.normal_matrix.T)[mesh.faces]
    colors = mesh.colors if key.vertex_colors and mesh.colors is not None \
        else np.ones_like(mesh.positions)
    cones = ab.triangle_cones(P, N, colors[mesh.faces])
    start = np.where(cones.ok, 0.0, np.inf)
    if key.brdf_table and len(draw.lights.dir_L) + len(draw.lights.point_pos) + \
            len(draw.lights.spot_pos):
        return np.full(len(mesh.faces), np.inf)    # a tabulated BRDF: no bound, per fragment
    total = start.copy()
    for sign in ((1.0, -1.0) if key.two_sided else (1.0,)):
        side = start.copy()
        for light in _lights(draw.lights):
            live = np.flatnonzero(side <= budget)
            if not live.size:
                break
            part = ab.subset(cones, live)
            to = _toward(light, part)
            lit = np.flatnonzero(~_dark(part, to, sign))    # the rest add exactly 0
            part, to, live = ab.subset(part, lit), ab.subset(to, lit), live[lit]
            weight, zero, rough = _light_term(light, part, to, key)
            side[live] += np.where(zero, 0.0, _term_bound(part, to, weight, rough, sign,
                                                          mesh.material, key))
        total = np.maximum(total, side)
    return total


def needs_fragments(draw, max_error: float) -> np.ndarray:
    """(F,) bool: True where the triangle must be lit per fragment for ``max_error`` levels.
    Cached per mesh while its transform (the camera), lights, key and budget stay the same, so
    a renderer switching between shadings, or the reference, does not classify again."""
    per_mesh = _CACHE.setdefault(draw.mesh, {})
    key = _cache_key(draw, max_error)
    if key not in per_mesh:
        if len(per_mesh) >= CACHE_PER_MESH:
            per_mesh.pop(next(iter(per_mesh)))
        budget = max_error * LEVEL - FLOAT_MARGIN
        mask = ~(error_bound(draw, budget) <= budget)
        mask.setflags(write=False)
        per_mesh[key] = mask
    return per_mesh[key]


CACHE_PER_MESH = 4
_CACHE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _cache_key(draw, max_error: float) -> tuple:
    tr = draw.transform
    arrays = (tr.model_rel, tr.normal_matrix) + tuple(vars(draw.lights).values())
    return (draw.key, float(max_error)) + tuple(np.ascontiguousarray(a).tobytes()
                                                 for a in arrays)


def _lights(lights):
    """Each light of a LightSet as (position or None, direction toward it or None, intensity,
    attenuation, range, spot (axis, cos cutoff, exponent) or None)."""
    for L, inten in zip(lights.dir_L, lights.dir_I, strict=True):
        yield None, L, inten, None, np.inf, None
    for i in range(len(lights.point_pos)):
        yield (lights.point_pos[i], None, lights.point_I[i], lights.point_att[i],
               lights.point_range[i], None)
    for i in range(len(lights.spot_pos)):
        yield (lights.spot_pos[i], None, lights.spot_I[i], lights.spot_att[i],
               lights.spot_range[i], (lights.spot_dir[i], lights.spot_cos[i], lights.spot_exp[i]))


def _toward(light, cones):
    pos, direction = light[:2]
    return ab.toward_direction(cones, direction) if pos is None else ab.toward_point(cones, pos)


def _dark(cones, to, sign) -> np.ndarray:
    """(F,) bool: N.L < 0 over the whole triangle (side sign * N): the light adds exactly 0."""
    phi = ab.angle(sign * cones.n_axis, to.axis)
    return phi - (cones.n_theta + to.theta + ab.ANGLE_EPS) >= np.pi / 2


def _light_term(light, cones, to, key):
    """(weight jet Il*att*spot*window, exactly-zero mask, rough mask) of one light."""
    pos, direction, inten, att, r, spot = light
    one = np.ones(len(cones.centre))
    weight = (inten.max() * one, 0 * one, 0 * one)
    none = np.zeros(len(one), dtype=bool)
    if pos is None:
        return weight, none, none
    if key.attenuated:
        weight = ab.product(weight, ab.attenuation_jet(att, to))
    zero, rough = none | (key.ranged & (to.d_lo >= r)), to.theta >= np.pi / 2
    if key.ranged and np.isfinite(r):
        weight = ab.product(weight, ab.window_jet(r, to))
    if spot is not None:
        spot_w, spot_zero, spot_rough = _spot_jet(to, *spot)
        weight, zero, rough = ab.product(weight, spot_w), zero | spot_zero, rough | spot_rough
    return weight, zero, rough


def _spot_jet(to, direction, cos_cutoff, exponent):
    """(jet of max(-L.D, 0)^e inside the cone, outside-everywhere mask, edge-may-cross mask)."""
    psi = ab.angle(-to.axis, np.asarray(direction))
    cutoff = float(np.arccos(np.clip(cos_cutoff, -1.0, 1.0)))
    lo, hi = psi - to.theta - ab.ANGLE_EPS, psi + to.theta + ab.ANGLE_EPS
    outside = lo > cutoff
    rough = ~outside & (hi >= cutoff)
    s_lo, s_hi = np.cos(np.minimum(hi, np.pi)), np.cos(np.maximum(lo, 0.0))
    rough |= (exponent < 2) & (exponent != 0) & (s_lo <= 0)
    jet = ab.power_jet(np.maximum(s_lo, 1e-30), s_hi, to.speed, to.accel, float(exponent))
    return jet, outside, rough


def _term_bound(cones, to, weight, rough, sign, material, key) -> np.ndarray:
    """(F,) bound on one light's |Gouraud - Phong| on one side (normal sign * N)."""
    n_axis = sign * cones.n_axis
    eye = ab.toward_point(cones, np.zeros(3))
    phi = ab.angle(n_axis, to.axis)
    spread = cones.n_theta + to.theta + ab.ANGLE_EPS
    dark = phi - spread >= np.pi / 2          # N.L < 0 everywhere: the term is exactly 0
    crosses = phi + spread >= np.pi / 2       # the terminator (and specular gate) may cross
    kd, ks = max(material.diffuse), max(material.specular) if key.specular else 0.0
    xd_lo, xd_hi = np.cos(np.minimum(phi + spread, np.pi)), np.cos(np.maximum(phi - spread, 0))
    xd = (xd_hi, cones.speed_N + to.speed,
          cones.accel_N + to.accel + 2 * cones.speed_N * to.speed)
    colour = (cones.c_hi, cones.c_speed, 0.0 * cones.c_hi)
    diffuse = ab.product(colour, xd)
    diffuse = tuple(kd * x for x in diffuse)
    lobe, lobe_rough, s_hi = _lobe(cones, eye, to, n_axis, material, key)
    T = tuple(d + ks * s for d, s in zip(diffuse, lobe, strict=True))
    g = ab.product(weight, T)
    crude = weight[0] * (kd * cones.c_hi * np.maximum(xd_hi, 0.0) + ks * s_hi)
    smooth = ~(rough | crosses | lobe_rough) & (xd_lo > 0)
    bound = np.where(smooth, np.minimum(g[2] / 6.0, crude), crude)
    return np.where(dark, 0.0, bound)


def _lobe(cones, eye, to, n_axis, material, key):
    """(jet of S, rough mask, upper bound of S) over the triangle for the specular model."""
    F = len(cones.centre)
    if not key.specular:
        z = np.zeros(F)
        return (z, z, z), np.zeros(F, bool), z
    if key.specular_model == "cook-torrance":
        peak = np.full(F, specular_peak(material, "cook-torrance"))
        return (peak, peak, peak), np.ones(F, bool), peak
    ns = float(material.shininess)
    lv = ab.angle(to.axis, eye.axis) + to.theta + eye.theta       # largest L-V angle
    cos_half = np.cos(np.minimum(lv, np.pi) / 2)                  # cos(a) >= this
    h_axis = ab.unit(to.axis + eye.axis)
    h_speed = (to.speed + eye.speed) / np.maximum(2 * cos_half, 1e-30)
    h_theta = np.where(cos_half > 0.1, (to.theta + eye.theta) / np.maximum(2 * cos_half, 1e-30),
                       np.pi)
    gamma = ab.angle(n_axis, h_axis)
    spread = cones.n_theta + h_theta + ab.ANGLE_EPS
    g_lo, g_hi = np.maximum(gamma - spread, 0.0), np.minimum(gamma + spread, np.pi)
    sin2_lo = np.minimum(np.sin(g_lo) ** 2, np.sin(g_hi) ** 2)    # sin^2 is unimodal on [0, pi]
    sin2_hi = np.where((g_lo <= np.pi / 2) & (g_hi >= np.pi / 2), 1.0,
                       np.maximum(np.sin(g_lo) ** 2, np.sin(g_hi) ** 2))
    if key.specular_model == "phong":
        x_hi = 1 - 2 * cos_half ** 2 * sin2_lo
        x_lo = 1 - 2 * sin2_hi
        r_speed = 2 * cones.speed_N + to.speed
        speed = r_speed + eye.speed
        r_accel = (4 * cones.accel_N + 3 * to.accel + 8 * cones.speed_N * to.speed
                   + 4 * cones.speed_N ** 2)
        accel = r_accel + 2 * r_speed * eye.speed + eye.accel
    else:
        x_hi, x_lo = np.cos(g_lo), np.cos(g_hi)
        h_accel = (to.accel + eye.accel) / np.maximum(2 * cos_half, 1e-30) + \
            ab.CURVE * h_speed ** 2
        speed = cones.speed_N + h_speed
        accel = cones.accel_N + h_accel + 2 * cones.speed_N * h_speed
    x_hi = np.clip(x_hi, 0.0, 1.0)
    rough = (0 < ns < 2) & (x_lo <= 0) | (cos_half <= 0.1)
    jet = ab.lobe_jet(x_lo, x_hi, speed, accel, ns)
    s_hi = np.ones(F) if ns == 0 else x_hi ** ns
    return jet, rough, s_hi

"""Ground truth for accuracy benchmarks: float64 per-pixel ray casting of exact surfaces.

A sphere (an ellipsoid is a sphere with a scaling ``model_matrix``) and a torus are
intersected exactly, one ray per pixel centre, and shaded with the *exact* surface normal by the
same illumination code as the reference backend (:func:`glshade.lighting.shade`, lights and
material packed by :mod:`glshade.plan.lightset`, terms selected by
:func:`glshade.plan.variant.variant_key`).
Conventions follow the renderers: pixel (row r, col c) samples GL window point
(c + 0.5, H - r - 0.5); positions are eye-relative world coordinates (float64).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from glshade.frame import Frame
from glshade.lighting import Surface, safe_normalize, shade
from glshade.model import primitives
from glshade.model.material import Material
from glshade.model.reprs import compact_repr
from glshade.model.scene import Scene
from glshade.model.validate import check_size
from glshade.plan.lightset import material_terms, pack_lights
from glshade.plan.transforms import ndc_near_far, projection_matrix, translation, view_rotation
from glshade.plan.variant import variant_key

FAMILIES = {"sphere": ("icosphere", "uv_sphere"), "torus": ("torus",)}


@dataclass(frozen=True, eq=False)
class ExactSurface:
    """An analytic surface in object space, placed in the world by ``model_matrix`` (4, 4).

    kind "sphere": centre 0, radius ``radius``.  kind "torus": around the object z axis,
    ring radius ``major``, tube radius ``minor``.  Lengths in world units (before the matrix).
    """

    __repr__ = compact_repr   # shapes, not values

    kind: str
    radius: float = 1.0
    major: float = 1.0
    minor: float = 0.35
    model_matrix: np.ndarray = field(default_factory=lambda: np.eye(4))

    def tessellate(self, family: str, level: int, material: Material, name=None):
        """The surface as a glshade mesh: ``family`` icosphere (level = subdivisions),
        uv_sphere (level = segments, rings = segments / 2) or torus (level = minor sections,
        major sections = level * major / minor)."""
        kw = {"model_matrix": self.model_matrix, **({"name": name} if name else {})}
        if family == "icosphere":
            return primitives.icosphere(level, self.radius, material, **kw)
        if family == "uv_sphere":
            return primitives.uv_sphere(level, max(level // 2, 2), self.radius, material, **kw)
        if family == "torus":
            major_sections = max(3, int(round(level * self.major / self.minor)))
            return primitives.torus(self.major, self.minor, major_sections, level, material,
                                    **kw)
        raise ValueError(f"family: {family!r} is not one of {FAMILIES[self.kind]}")

    def intersect(self, o: np.ndarray, d: np.ndarray):
        """First hit of rays o + t d (object space, (K, 3) each) with t >= 0.
        Returns t (K,) (inf where missed) and the unit object-space normal (K, 3)."""
        if self.kind == "sphere":
            t = _sphere_hit(o, d, self.radius)
            p = o + np.nan_to_num(t, posinf=0.0)[:, None] * d
            return t, safe_normalize(p)
        t = _torus_hit(o, d, self.major, self.minor)
        p = o + np.nan_to_num(t, posinf=0.0)[:, None] * d
        return t, _torus_normal(p, self.major)


def _sphere_roots(o, d, radius):
    """Both roots t_lo <= t_hi of |o + t d| = radius (stable quadratic); inf where missed."""
    a = np.sum(d * d, axis=1)
    b = np.sum(o * d, axis=1)                       # half of the linear coefficient
    c = np.sum(o * o, axis=1) - radius * radius
    disc = b * b - a * c
    ok = disc >= 0
    q = -(b + np.copysign(np.sqrt(np.where(ok, disc, 0.0)), b))   # no cancellation
    with np.errstate(divide="ignore", invalid="ignore"):
        t1, t2 = q / a, c / q
    lo, hi = np.minimum(t1, t2), np.maximum(t1, t2)
    return np.where(ok, lo, np.inf), np.where(ok, hi, np.inf)


def _sphere_hit(o, d, radius):
    """Smallest t >= 0 of |o + t d| = radius, inf where none."""
    lo, hi = _sphere_roots(o, d, radius)
    return np.where(lo >= 0, lo, np.where(hi >= 0, hi, np.inf))


def _torus_sdf(p, major, minor):
    ring = np.hypot(p[:, 0], p[:, 1]) - major
    return np.hypot(ring, p[:, 2]) - minor


def _torus_normal(p, major):
    ring = p.copy()
    ring[:, 2] = 0.0
    ring = safe_normalize(ring) * major
    return safe_normalize(p - ring)


def _torus_hit(o, d, major, minor, eps=1e-9, max_steps=150):
    """First hit t (K,) of o + t d with the torus (inf where missed): sphere tracing on its
    exact distance field (never steps past the first hit); rays still undecided after
    ``max_steps`` (grazing) get the quartic's smallest real root; then Newton polishing."""
    scale = np.linalg.norm(d, axis=1)
    u = d / scale[:, None]
    lo, t_exit = _sphere_roots(o, u, major + minor)    # the bounding sphere
    t = np.maximum(lo, 0.0)
    active = np.flatnonzero(np.isfinite(t) & (t_exit >= 0))
    hit = np.zeros(len(o), dtype=bool)
    for _ in range(max_steps):
        dist = _torus_sdf(o[active] + t[active, None] * u[active], major, minor)
        done = dist < eps
        hit[active[done]] = True
        t[active] += np.where(done, 0.0, dist)
        active = active[~done & (t[active] <= t_exit[active])]
        if not len(active):
            break
    if len(active):
        s = _torus_quartic_root(o[active] + t[active, None] * u[active], u[active], major,
                                minor)
        hit[active] = np.isfinite(s)
        t[active] += np.nan_to_num(s, posinf=0.0)
    for _ in range(3):                              # Newton on sdf(o + t u) = 0
        p = o + np.where(hit, t, 0.0)[:, None] * u
        slope = np.sum(_torus_normal(p, major) * u, axis=1)
        ok = hit & (np.abs(slope) > 1e-3)
        t = t - np.where(ok, _torus_sdf(p, major, minor) / np.where(ok, slope, 1.0), 0.0)
    return np.where(hit, t / scale, np.inf)


def _torus_quartic_root(p0, u, major, minor):
    """Smallest real s >= 0 with p0 + s u on the torus (|u| = 1), inf if none: roots of
    (|p|^2 + R^2 - r^2)^2 - 4 R^2 (px^2 + py^2) from the companion matrices' eigenvalues."""
    k = np.sum(p0 * p0, axis=1) + major ** 2 - minor ** 2
    g = np.sum(p0 * u, axis=1)
    a2 = u[:, 0] ** 2 + u[:, 1] ** 2
    b1 = p0[:, 0] * u[:, 0] + p0[:, 1] * u[:, 1]
    c0 = p0[:, 0] ** 2 + p0[:, 1] ** 2
    r4 = 4 * major ** 2
    coeffs = np.stack([4 * g, 4 * g * g + 2 * k - r4 * a2, 4 * g * k - 2 * r4 * b1,
                       k * k - r4 * c0], axis=1)        # monic: s^4 + c3 s^3 + ... + c0
    companion = np.zeros((len(p0), 4, 4))
    companion[:, 0, :] = -coeffs
    companion[:, 1, 0] = companion[:, 2, 1] = companion[:, 3, 2] = 1.0
    roots = np.linalg.eigvals(companion)
    real = (np.abs(roots.imag) < 1e-6) & (roots.real >= -1e-9)
    return np.where(real, roots.real, np.inf).min(axis=1)


def camera_rays(camera, size):
    """Eye-relative world rays through the pixel centres: origins and directions (H*W, 3);
    t = 0 on the near plane, t = 1 on the far plane (works for both projections)."""
    width, height = check_size(size)
    cols, rows = np.meshgrid(np.arange(width) + 0.5, height - np.arange(height) - 0.5)
    ndc = np.stack([2 * cols.ravel() / width - 1, 2 * rows.ravel() / height - 1], axis=1)
    inv = np.linalg.inv(projection_matrix(camera, width / height) @ view_rotation(camera))
    ends = []
    for z in ndc_near_far(camera):
        h = np.hstack([ndc, np.full((len(ndc), 1), z), np.ones((len(ndc), 1))]) @ inv.T
        ends.append(h[:, :3] / h[:, 3:])
    return ends[0], ends[1] - ends[0]


@dataclass
class Hits:
    """Ray-cast geometry at one size: P, N (H*W, 3) eye-relative world position and unit
    normal of the nearest hit, index (H*W,) which surface (-1: none), t (H*W,) ray parameter
    (0 near plane, 1 far plane), size (W, H), ms: casting time."""

    __repr__ = compact_repr   # shapes, not values

    P: np.ndarray
    N: np.ndarray
    index: np.ndarray
    t: np.ndarray
    size: tuple[int, int]
    ms: float

    @property
    def mask(self) -> np.ndarray:
        return self.index >= 0


def cast(surfaces, camera, size) -> Hits:
    """Intersect every pixel ray with each of ``surfaces`` (one or a list) in float64 and keep
    the nearest hit between the near and far planes."""
    t0 = time.perf_counter()
    surfaces = [surfaces] if isinstance(surfaces, ExactSurface) else list(surfaces)
    o, d = camera_rays(camera, size)
    best = np.full(len(o), np.inf)
    index = np.full(len(o), -1)
    N = np.zeros_like(o)
    for i, surface in enumerate(surfaces):
        inv = np.linalg.inv(translation(-np.asarray(camera.eye, float)) @ surface.model_matrix)
        t, n_obj = surface.intersect(o @ inv[:3, :3].T + inv[:3, 3], d @ inv[:3, :3].T)
        near = (t <= 1.0) & (t < best)
        normal_matrix = np.linalg.inv(surface.model_matrix[:3, :3]).T
        N[near] = safe_normalize(n_obj[near] @ normal_matrix.T)
        best[near], index[near] = t[near], i
    P = o + np.where(index >= 0, best, 0.0)[:, None] * d
    return Hits(P, N, index, best, check_size(size), 1e3 * (time.perf_counter() - t0))


def shade_hits(scene: Scene, hits: Hits) -> Frame:
    """Shade ray-cast ``hits``: surface i gets the material and variant key of
    ``scene.meshes[i]`` (vertex colours are not supported: c = 1)."""
    t0 = time.perf_counter()
    width, height = hits.size
    color = np.broadcast_to(np.asarray(scene.background, float), (width * height, 3)).copy()
    lights = pack_lights(scene)
    keys = tuple(variant_key(scene, m, "phong") for m in scene.meshes)
    for i, (mesh, key) in enumerate(zip(scene.meshes, keys, strict=True)):
        sel = np.flatnonzero(hits.index == i)
        P, N = hits.P[sel], hits.N[sel]
        color[sel] = shade(Surface(P, N, safe_normalize(-P), np.ones_like(P)),
                           material_terms(mesh.material, scene.ambient), lights, key)
    frame = Frame(color=color.reshape(height, width, 3), mask=hits.mask.reshape(height, width),
                  shading="exact", backend="raycast", keys=keys)
    frame.timings = {"cast_ms": hits.ms, "shade_ms": 1e3 * (time.perf_counter() - t0)}
    return frame


def render_exact(scene: Scene, surfaces, size=(512, 512)) -> Frame:
    """Ground-truth Frame (colour float64) of ``surfaces`` (one per scene mesh) lit as
    ``scene``."""
    return shade_hits(scene, cast(surfaces, scene.camera, size))

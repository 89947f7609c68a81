"""A conservative per-triangle bound of |Gouraud - Phong|, for ``shading="adaptive"``.

Both shadings see the same function g(b) = shade(P(b), normalize(n(b))) of the perspective-
correct barycentrics b (P and n interpolated linearly): Phong evaluates it per fragment, Gouraud
interpolates its vertex values.  Where g is twice differentiable over the triangle, Taylor's
theorem with the variance identity gives

    |sum_i b_i g(e_i) - g(b)| <= K / 6,     K = sup |d^2 g / dt^2| per unit of |delta|_B,

with |.|_B the norm of barycentric displacements in which every edge has length 1 (so
sum_i b_i |e_i - b|_B^2 = sum_{i<j} b_i b_j <= 1/3).  K is bounded from *jets* (value, first,
second derivative bounds) of each factor: the speeds of the unit vectors N, L, V, H come from
the largest stretch of the linear maps (normal, position) per unit |delta|_B, and
normalize(a + t b) has |u''| <= |n''| / r + (2 / sqrt 3) |n'|^2 / r^2.  The highlight enters as
max(x, 0)^ns with x = R.V <= 1 - 2 cos^2(a) sin^2(gamma) (a: half the L-V angle, gamma: the
N-H angle; an identity) or x = N.H = cos(gamma), and |x'| <= (|R'| + |V'|) sqrt(1 - x^2)
(R' is normal to R), so triangles whose normal cone keeps away from every peak are cheap.

Where g is not smooth over the triangle -- the terminator N.L = 0 (and the specular gate) or a
spot cone's edge may cross it, or max(x, 0)^ns with ns < 2 reaches x = 0 -- the bound falls back
to the light's whole range: both values lie in [0, w_hi (kd c_hi + ks S_hi)].  Lights that
provably add exactly 0 (dark side, outside the spot cone, beyond the range) add nothing.
Everything is float64 NumPy over all triangles of a mesh at once; units: linear intensity.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

CURVE = 2.0 / np.sqrt(3.0)   # |u''| <= CURVE |n'|^2 / r^2 for u = normalize(n), n linear
ANGLE_EPS = 1e-6             # radians kept back at every cone test, for float32 evaluation


@dataclass(frozen=True)
class TriangleCones:
    """Per triangle (F,) of one draw, eye-relative world space (eye at the origin).

    centre (F, 3): centroid; radius: largest centre-vertex distance (a ball holding the
    triangle); stretch_P: largest |dP| per unit |delta|_B; n_axis (F, 3), n_theta: a cone
    (radians) holding every interpolated normal direction; speed_N, accel_N: bounds of |N'|,
    |N''|; c_hi, c_speed: largest vertex colour and |dc| per unit |delta|_B; ok: False where
    the triangle is degenerate for the bound (normals spread >= 60 deg, eye inside its ball).
    """

    centre: np.ndarray
    radius: np.ndarray
    stretch_P: np.ndarray
    n_axis: np.ndarray
    n_theta: np.ndarray
    speed_N: np.ndarray
    accel_N: np.ndarray
    c_hi: np.ndarray
    c_speed: np.ndarray
    ok: np.ndarray


def dot(a, b) -> np.ndarray:
    """Row-wise dot product of (F, k) arrays (einsum: several times faster than sum(a * b))."""
    a, b = np.broadcast_arrays(a, b)
    return np.einsum("ij,ij->i", a, b)


def norm(a) -> np.ndarray:
    return np.sqrt(dot(a, a))


def unit(a) -> np.ndarray:
    """Rows of ``a`` scaled to unit length (zero rows stay zero)."""
    n = norm(a)
    return a / np.where(n > 0, n, 1.0)[:, None]


def stretch(values: np.ndarray) -> np.ndarray:
    """(F,) operator norm of delta -> sum_k delta_k v_k per unit |delta|_B, for vertex values
    ``values`` (F, 3, k): the largest singular value of [v0 - v1, (v0 + v1 - 2 v2) / sqrt 3]."""
    a = values[:, 0] - values[:, 1]
    b = (values[:, 0] + values[:, 1] - 2.0 * values[:, 2]) / np.sqrt(3.0)
    aa, bb, ab = dot(a, a), dot(b, b), dot(a, b)
    half = 0.5 * (aa + bb)
    return np.sqrt(half + np.sqrt(np.maximum(0.25 * (aa - bb) ** 2 + ab * ab, 0.0)))


def angle(a, b) -> np.ndarray:
    """(F,) angles (radians) between rows of unit vectors (either may be one (3,) vector)."""
    return np.arccos(np.clip(dot(np.atleast_2d(a), np.atleast_2d(b)), -1.0, 1.0))


def triangle_cones(P: np.ndarray, N: np.ndarray, c: np.ndarray) -> TriangleCones:
    """:class:`TriangleCones` from per-corner positions P, unit normals N, colours c, each
    (F, 3, 3)."""
    centre = (P[:, 0] + P[:, 1] + P[:, 2]) / 3.0
    radius = np.max([norm(P[:, k] - centre) for k in range(3)], axis=0)
    n_axis = unit(N[:, 0] + N[:, 1] + N[:, 2])
    cos_min = np.min([dot(N[:, k], n_axis) for k in range(3)], axis=0)
    r_min = np.maximum(cos_min, 1e-3)      # |interpolated normal| >= its projection on the axis
    speed_N = stretch(N) / r_min
    ok = (cos_min > 0.5) & (norm(centre) > 2.0 * radius)
    c_speed = np.max([stretch(c[..., k:k + 1]) for k in range(3)], axis=0)
    return TriangleCones(centre, radius, stretch(P), n_axis, np.arccos(np.clip(cos_min, -1, 1)),
                         speed_N, CURVE * speed_N ** 2, c.max(axis=(1, 2)), c_speed, ok)


def subset(per_triangle, index: np.ndarray):
    """A TriangleCones or Toward of the triangles ``index`` only."""
    return type(per_triangle)(*(getattr(per_triangle, f)[index]
                                for f in per_triangle.__dataclass_fields__))


def product(a, b):
    """Jet (value, |first|, |second| derivative bounds) of the product of two jets."""
    return a[0] * b[0], a[1] * b[0] + a[0] * b[1], a[2] * b[0] + 2 * a[1] * b[1] + a[0] * b[2]


def power_jet(lo, hi, speed, accel, p):
    """Jet of x^p for x in [lo, hi] (lo > 0 where p < 2), |x'| <= speed, |x''| <= accel."""
    if p == 0:
        one = np.ones_like(hi)
        return one, 0 * one, 0 * one
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        top1 = hi ** (p - 1) if p >= 1 else lo ** (p - 1)
        top2 = hi ** (p - 2) if p >= 2 else lo ** (p - 2)
        second = p * abs(p - 1) * top2 * speed ** 2 + p * top1 * accel
    return hi ** p, p * top1 * speed, np.where(np.isnan(second), np.inf, second)


def lobe_jet(lo, hi, speed, accel, p):
    """Jet of max(x, 0)^p for the specular lobe, x = cos(angle) in [lo, hi], with
    |x'| <= speed * sqrt(1 - x^2): the f'' x'^2 term is p (p-1) max x^(p-2) (1 - x^2) speed^2,
    largest at x^2 = (p-2)/p.  Valid for p >= 2, or lo > 0 (then the max is at lo)."""
    if p == 0:
        one = np.ones_like(hi)
        return one, 0 * one, 0 * one
    lo_c = np.clip(lo, 0.0, 1.0)
    peak = np.sqrt(max(p - 2.0, 0.0) / p)
    x = np.clip(peak, lo_c, hi) if p >= 2 else lo_c
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        h = np.where(x > 0, x ** (p - 2) * (1 - x * x), 0.0 if p > 2 else np.inf)
        top1 = hi ** (p - 1) if p >= 1 else lo_c ** (p - 1)
        second = p * abs(p - 1) * h * speed ** 2 + p * top1 * accel
    return hi ** p, p * top1 * speed, np.where(np.isnan(second), np.inf, second)


@dataclass(frozen=True)
class Toward:
    """Unit directions toward something (the eye or a light) over each triangle: axis (F, 3),
    cone half-angle theta (F,), |u'| <= speed, |u''| <= accel, distance d in [d_lo, d_hi]
    with |d'| <= d_speed, |d''| <= d_accel (zeros for a directional light)."""

    axis: np.ndarray
    theta: np.ndarray
    speed: np.ndarray
    accel: np.ndarray
    d_lo: np.ndarray
    d_hi: np.ndarray
    d_speed: np.ndarray
    d_accel: np.ndarray


def toward_point(cones: TriangleCones, point) -> Toward:
    """Directions from the triangle's points toward ``point`` (3,) (eye-relative)."""
    offset = np.asarray(point, dtype=np.float64) - cones.centre
    dist = norm(offset)
    d_lo = np.maximum(dist - cones.radius, 1e-30)
    speed = cones.stretch_P / d_lo
    theta = np.arcsin(np.clip(cones.radius / np.maximum(dist, 1e-30), 0.0, 1.0))
    theta = np.where(dist > cones.radius, theta, np.pi)
    return Toward(unit(offset), theta, speed, CURVE * speed ** 2, d_lo,
                  dist + cones.radius, cones.stretch_P, cones.stretch_P ** 2 / d_lo)


def toward_direction(cones: TriangleCones, direction) -> Toward:
    """A fixed unit direction (a directional light)."""
    zero = np.zeros(len(cones.centre))
    axis = np.tile(np.asarray(direction, dtype=np.float64), (len(zero), 1))
    return Toward(axis, zero, zero, zero, zero, zero, zero, zero)


def attenuation_jet(coeffs, to: Toward):
    """Jet of 1 / (a + b d + c d^2) (a, b, c >= 0: decreasing in d)."""
    a, b, c = coeffs
    q_lo = np.maximum(a + b * to.d_lo + c * to.d_lo ** 2, 1e-20)
    dq = b + 2 * c * to.d_hi
    first = dq * to.d_speed / q_lo ** 2
    second = (2 * (dq * to.d_speed) ** 2 / q_lo + 2 * c * to.d_speed ** 2
              + dq * to.d_accel) / q_lo ** 2
    return 1.0 / q_lo, first, second


def window_jet(r: float, to: Toward):
    """Jet of the range window (1 - x^4)^2, x = d / r in [0, 1]: |W_x| <= 8 x^3,
    |W_xx| <= 24 x^2 + 32 x^6."""
    x_lo, x_hi = np.clip(to.d_lo / r, 0, 1), np.clip(to.d_hi / r, 0, 1)
    wx, wxx = 8 * x_hi ** 3, 24 * x_hi ** 2 + 32 * x_hi ** 6
    return ((1 - x_lo ** 4) ** 2, wx * to.d_speed / r,
            wxx * (to.d_speed / r) ** 2 + wx * to.d_accel / r)

"""Velvet: a forest of vertical fibres (cylinders standing on a plane), the second showcase of
Westin, Arvo and Torrance 1992.  No closed form; isotropic.  See :mod:`glshade.brdf.micro`
for the ``trace(wi, rng) -> (wo, w, bounces)`` protocol.

Geometry (explicit, traced exactly): the plane z = 0 is cut into unit cells; cell (i, j)
holds one fibre, a cylinder of radius r and height h whose axis stands at
(i + 1/2 + a ex, j + 1/2 + a ey), a = 1/2 - r, (ex, ey) uniform in [-1, 1]^2 from a hash of
(i, j) and a layout key drawn per ``trace`` call: every fibre lies inside its own cell, so a
ray only tests the fibre of the cell it is in and walks from cell to cell (2-D DDA).  Each
ray's azimuth is turned by a random angle before tracing (and its exit direction turned back),
which is a random rotation of the forest: the surface is statistically isotropic.  Fibre
sides and tops are Lambertian of albedo ``fibre_albedo``, the base of albedo ``base_albedo``.

Rays land uniformly on the plane z = h (the fibre tops); one inside a fibre's top disc
reflects off the cap; the others enter the layer 0 < z < h and meet, event by event, the
fibre side of their cell (the entering root of the ray-circle quadratic), the cell wall, the
base (z = 0) or the top plane (z = h, going up: escape).  Vectorised over rays: the Python
loop runs over events.
"""
from __future__ import annotations

import numpy as np

from glshade.brdf.sampling import sample_cosine

_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)


def _mix(x):
    """splitmix64 finaliser, uint64 -> uint64 (wrapping arithmetic)."""
    x = (x ^ (x >> np.uint64(30))) * _M1
    x = (x ^ (x >> np.uint64(27))) * _M2
    return x ^ (x >> np.uint64(31))


def cell_uniform(i, j, key, k):
    """Deterministic uniform numbers in [0, 1) per cell (i, j) (int64 arrays), layout ``key``
    (uint64) and stream k (0, 1, ...)."""
    with np.errstate(over="ignore"):
        x = (i.astype(np.uint64) * np.uint64(0x9E3779B97F4A7C15)
             ^ j.astype(np.uint64) * np.uint64(0xC2B2AE3D27D4EB4F)
             ^ (key + np.uint64(k) * np.uint64(0x165667B19E3779F9)))
        return (_mix(_mix(x)) >> np.uint64(11)).astype(np.float64) * (1.0 / 2.0 ** 53)


def lambert_about(n, rng):
    """Cosine-weighted directions about unit normals n (N, 3) that are either +z or
    horizontal (n_z = 0), (N, 3)."""
    s = sample_cosine(n.shape[0], rng)
    horiz = np.abs(n[:, 2]) < 0.5
    # horizontal n: frame (t1, t2, n) = ((-ny, nx, 0), (0, 0, 1), n)
    hx = -n[:, 1] * s[:, 0] + n[:, 0] * s[:, 2]
    hy = n[:, 0] * s[:, 0] + n[:, 1] * s[:, 2]
    out = np.where(horiz[:, None], np.stack([hx, hy, s[:, 1]], axis=-1), s)
    return out


class Velvet:
    """Vertical Lambertian fibres of radius ``radius`` and height ``height`` (in cell units,
    one fibre per unit cell, so the fibre density is 1 and the top coverage pi r^2) on a
    Lambertian base.  Dark base + bright fibres gives velvet's signature: little reflection
    looking straight down between the fibres, bright fibre sides at grazing angles
    (rim brightening) and back-scatter toward the light (the lit sides face it).
    Rays still inside after ``max_bounces`` reflections or ``max_events`` events are lost
    (w = 0, counted)."""

    name = "velvet"
    isotropic = True
    param_help = {"radius": "fibre radius in cell units (one fibre per cell), in (0, 0.5)",
                  "height": "fibre height in cell units, > 0",
                  "fibre_albedo": "Lambertian albedo of the fibres, in [0, 1]",
                  "base_albedo": "Lambertian albedo of the base, in [0, 1]",
                  "max_bounces": "reflections traced before a ray counts as lost",
                  "max_events": "ray events (fibre, wall, base) before a ray counts as lost"}

    def __init__(self, radius=0.15, height=4.0, fibre_albedo=0.8, base_albedo=0.1,
                 max_bounces=64, max_events=4096):
        if not 0.0 < radius < 0.5:
            raise ValueError(f"radius: must be in (0, 0.5) cell units, got {radius}")
        if not height > 0.0:
            raise ValueError(f"height: must be > 0, got {height}")
        for field, v in (("fibre_albedo", fibre_albedo), ("base_albedo", base_albedo)):
            if not 0.0 <= v <= 1.0:
                raise ValueError(f"{field}: albedo must be in [0, 1], got {v}")
        self.radius, self.height = float(radius), float(height)
        self.fibre_albedo, self.base_albedo = float(fibre_albedo), float(base_albedo)
        self.max_bounces, self.max_events = int(max_bounces), int(max_events)

    def params(self):
        return {"radius": self.radius, "height": self.height,
                "fibre_albedo": self.fibre_albedo, "base_albedo": self.base_albedo,
                "max_bounces": self.max_bounces, "max_events": self.max_events}

    def fibre_centres(self, i, j, key):
        """Axis positions (x, y) of the fibres of cells (i, j), two (N,) arrays."""
        a = 0.5 - self.radius
        ex = 2.0 * cell_uniform(i, j, key, 0) - 1.0
        ey = 2.0 * cell_uniform(i, j, key, 1) - 1.0
        return i + 0.5 + a * ex, j + 0.5 + a * ey

    def trace(self, wi, rng):
        wi = np.asarray(wi, dtype=np.float64)
        n = wi.shape[0]
        key = np.uint64(rng.integers(0, 2 ** 63))
        ang = 2.0 * np.pi * rng.random(n)
        ca, sa = np.cos(ang), np.sin(ang)
        d = np.stack([-(ca * wi[:, 0] - sa * wi[:, 1]), -(sa * wi[:, 0] + ca * wi[:, 1]),
                      -wi[:, 2]], axis=-1)
        p = np.concatenate([1024.0 * rng.random((n, 2)), np.full((n, 1), self.height)], 1)
        wo, w, nb = self._walk(p, d, key, rng)
        x, y = wo[:, 0].copy(), wo[:, 1].copy()
        wo[:, 0], wo[:, 1] = ca * x + sa * y, -sa * x + ca * y
        return wo, w, nb

    def _walk(self, p, d, key, rng):
        """Trace rays at points p (N, 3) on the top plane travelling along d (N, 3, d_z < 0)."""
        n = p.shape[0]
        r = self.radius
        wo, w_out = np.zeros((n, 3)), np.zeros(n)
        nb_out = np.full(n, self.max_bounces, dtype=np.int64)
        ci, cj = np.floor(p[:, 0]).astype(np.int64), np.floor(p[:, 1]).astype(np.int64)
        cx, cy = self.fibre_centres(ci, cj, key)
        cap = (p[:, 0] - cx) ** 2 + (p[:, 1] - cy) ** 2 < r * r
        w = np.ones(n)
        nb = np.zeros(n, dtype=np.int64)
        if np.any(cap):                              # top disc: one reflection, then out
            wo[cap] = sample_cosine(int(cap.sum()), rng)
            w_out[cap], nb_out[cap] = self.fibre_albedo, 1
        idx = np.nonzero(~cap)[0]
        p, d, ci, cj, w, nb = p[idx], d[idx], ci[idx], cj[idx], w[idx], nb[idx]
        for _ in range(self.max_events):
            if idx.size == 0:
                break
            t, kind, cx, cy = self.next_event(p, d, ci, cj, key)
            p = p + t[:, None] * d
            ci = ci + np.where(kind == 3, np.sign(d[:, 0]).astype(np.int64), 0)
            cj = cj + np.where(kind == 4, np.sign(d[:, 1]).astype(np.int64), 0)
            d, w, nb = self._scatter(p, d, w, nb, kind, cx, cy, rng)
            top = kind == 2
            out = top | (nb > self.max_bounces)
            if np.any(out):
                e = idx[top]
                wo[e], w_out[e], nb_out[e] = d[top], w[top], nb[top]
                keep = ~out
                idx, p, d, ci, cj, w, nb = (idx[keep], p[keep], d[keep], ci[keep], cj[keep],
                                            w[keep], nb[keep])
        return wo, w_out, nb_out

    def _scatter(self, p, d, w, nb, kind, cx, cy, rng):
        """Lambertian reflection of the rays whose event is a fibre side (kind 0, radial
        normal about the axis (cx, cy)) or the base (kind 1, normal +z; p_z is set to 0
        exactly); returns the new (d, w, nb).  Other rays pass unchanged."""
        side, base = kind == 0, kind == 1
        bounce = side | base
        if not np.any(bounce):
            return d, w, nb
        normal = np.zeros_like(d)
        normal[:, 2] = np.where(side, 0.0, 1.0)
        rx, ry = p[side, 0] - cx[side], p[side, 1] - cy[side]
        rn = np.hypot(rx, ry)
        normal[side, 0], normal[side, 1] = rx / rn, ry / rn
        d = np.where(bounce[:, None], lambert_about(normal, rng), d)
        w = w * np.where(side, self.fibre_albedo, np.where(base, self.base_albedo, 1.0))
        p[base, 2] = 0.0
        return d, w, nb + bounce

    def next_event(self, p, d, ci, cj, key):
        """Distance t (N,) to the next event and its kind (N,): 0 fibre side, 1 base, 2 top
        plane, 3 cell wall in x, 4 cell wall in y; and the fibre axis (cx, cy) of the cell."""
        r, h = self.radius, self.height
        cx, cy = self.fibre_centres(ci, cj, key)
        ox, oy = p[:, 0] - cx, p[:, 1] - cy
        a = d[:, 0] ** 2 + d[:, 1] ** 2
        b = ox * d[:, 0] + oy * d[:, 1]
        c = ox * ox + oy * oy - r * r
        disc = b * b - a * c
        with np.errstate(divide="ignore", invalid="ignore"):
            hit = (b < 0.0) & (disc > 0.0) & (a > 0.0)
            t_side = np.where(hit, (-b - np.sqrt(np.maximum(disc, 0.0))) / a, np.inf)
            t_side = np.where(t_side > 0.0, t_side, np.where(hit & (c <= 0.0), 0.0, t_side))
            t_z = np.where(d[:, 2] < 0.0, -p[:, 2] / d[:, 2],
                           np.where(d[:, 2] > 0.0, (h - p[:, 2]) / d[:, 2], np.inf))
            t_x = np.where(d[:, 0] > 0.0, (ci + 1.0 - p[:, 0]) / d[:, 0],
                           np.where(d[:, 0] < 0.0, (ci - p[:, 0]) / d[:, 0], np.inf))
            t_y = np.where(d[:, 1] > 0.0, (cj + 1.0 - p[:, 1]) / d[:, 1],
                           np.where(d[:, 1] < 0.0, (cj - p[:, 1]) / d[:, 1], np.inf))
        ts = np.stack([t_side, t_z, t_z, t_x, t_y], axis=-1)
        ts[:, 1] = np.where(d[:, 2] < 0.0, ts[:, 1], np.inf)
        ts[:, 2] = np.where(d[:, 2] > 0.0, ts[:, 2], np.inf)
        kind = np.argmin(ts, axis=-1)
        t = np.maximum(ts[np.arange(ts.shape[0]), kind], 0.0)
        return t, kind, cx, cy

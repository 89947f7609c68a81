"""Micro-geometries of the virtual gonioreflectometer (:mod:`glshade.brdf.gonio`), float64
NumPy, vectorised over rays (Python loops only over the bounce count).

Each geometry has ``.name``, ``.isotropic``, ``.params()`` and ``trace(wi, rng) -> (wo, w,
bounces)``: ``wi`` (N, 3) unit directions toward the light (rays travel along -wi and land at
uniformly random points of the periodic footprint, which the geometry samples itself), ``wo``
(N, 3) exit directions, ``w`` (N,) throughput, ``bounces`` (N,) int.

  LambertPlane(rho)                 f = rho/pi
  BeckmannMicrosurface(m, ...)      single bounce: D G1(wi) G1(wo) / (4 cos cos), F = 1
  VGrooves(m, ...)                  single bounce: D G_vcavity / (4 cos cos), F = 1
  BrushedMetal(depth, ...)          parallel circular-arc mirror grooves (anisotropic)
"""
from __future__ import annotations

import numpy as np

from glshade.brdf.analytic import beckmann_lambda, ndtr, npdf


# --------------------------------------------------------------------------- sampling helpers


def sample_cosine(n, rng):
    """n directions with pdf cos(theta)/pi on the upper hemisphere, (n, 3)."""
    u1 = rng.random(n)
    u2 = rng.random(n)
    r = np.sqrt(u1)
    phi = 2.0 * np.pi * u2
    return np.stack([r * np.cos(phi), r * np.sin(phi), np.sqrt(1.0 - u1)], axis=-1)


def sample_beckmann_normals(n, m, rng):
    """n microfacet normals with pdf D(h) (N.h) (Beckmann, rms slope m), (n, 3).

    The slopes (-h_x/h_z, -h_y/h_z) are independent N(0, m^2/2)."""
    sig = m / np.sqrt(2.0)
    sx = sig * rng.standard_normal(n)
    sy = sig * rng.standard_normal(n)
    h = np.stack([-sx, -sy, np.ones(n)], axis=-1)
    return h / np.linalg.norm(h, axis=-1, keepdims=True)


def _sample_slope_x(nu, u, tol=1e-11, max_iter=80):
    """Solve nu Phi(t) + phi(t) = u (nu Phi(nu) + phi(nu)) for t < nu (vectorised).

    This inverts the CDF of the density (nu - t)_+ phi(t): the x-slope (in units of m/sqrt 2)
    of a Beckmann visible normal seen from a direction with cot(theta) = nu m / sqrt 2.
    Safeguarded Newton on a bracket [lo, hi]."""
    nu = np.clip(nu, -30.0, 1e8)
    target = u * (nu * ndtr(nu) + npdf(nu))
    lo = np.minimum(nu, 0.0) - 9.0
    hi = np.minimum(nu, 9.0)
    t = np.where(nu > 0.0, np.minimum(0.0, hi), nu - 1.0 / (1.0 - nu))
    t = np.clip(t, lo, hi)
    active = np.arange(t.size)
    for _ in range(max_iter):
        ta, na = t[active], nu[active]
        g = na * ndtr(ta) + npdf(ta) - target[active]
        dg = (na - ta) * npdf(ta)
        pos = g > 0.0
        hi[active] = np.where(pos, ta, hi[active])
        lo[active] = np.where(pos, lo[active], ta)
        with np.errstate(divide="ignore", invalid="ignore"):
            tn = ta - g / dg
        la, ha = lo[active], hi[active]
        bad = ~np.isfinite(tn) | (tn <= la) | (tn >= ha)
        tn = np.where(bad, 0.5 * (la + ha), tn)
        step = np.abs(tn - ta)
        t[active] = tn
        done = (step < tol) | ((ha - la) < tol)
        active = active[~done]
        if active.size == 0:
            break
    return t


def sample_beckmann_vndf(wi, m, rng):
    """Beckmann visible normals for directions wi (n, 3) (wi may point below the horizon):
    pdf <wi.h>_+ D(h) / int <wi.h>_+ D, (n, 3).  Exact (CDF inversion, no rejection)."""
    sig = m / np.sqrt(2.0)
    wx, wy, wz = wi[:, 0], wi[:, 1], wi[:, 2]
    sxy = np.hypot(wx, wy)
    ok = sxy > 1e-300
    cph = np.where(ok, wx / np.where(ok, sxy, 1.0), 1.0)
    sph = np.where(ok, wy / np.where(ok, sxy, 1.0), 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        nu = np.where(ok, wz / (np.where(ok, sxy, 1.0) * sig), np.sign(wz) * 1e8)
    tx = _sample_slope_x(nu, rng.random(wi.shape[0]))
    ty = rng.standard_normal(wi.shape[0])
    hx, hy = -sig * tx, -sig * ty
    hx, hy = cph * hx - sph * hy, sph * hx + cph * hy
    h = np.stack([hx, hy, np.ones_like(hx)], axis=-1)
    return h / np.linalg.norm(h, axis=-1, keepdims=True)


def _reflect(d, n):
    """Mirror the travel direction d (n, 3) about unit normals n (n, 3)."""
    return d - 2.0 * np.sum(d * n, axis=-1, keepdims=True) * n


def _check_mode(bounces):
    if bounces not in ("single", "multi"):
        raise ValueError(f"bounces: {bounces!r} is not one of single, multi")
    return bounces


# --------------------------------------------------------------------------- micro-geometries


class LambertPlane:
    """A flat Lambertian plane of albedo rho: every ray reflects once, wo ~ cos/pi, w = rho.
    Answer: f = rho/pi, C = (rho/pi) a a^T with a_j = int_H Y_j cos dw."""

    name = "lambert-plane"
    isotropic = True

    def __init__(self, rho=0.5):
        if not 0.0 <= rho <= 1.0:
            raise ValueError(f"rho: albedo must be in [0, 1], got {rho}")
        self.rho = float(rho)

    def params(self):
        return {"rho": self.rho}

    def trace(self, wi, rng):
        n = wi.shape[0]
        wo = sample_cosine(n, rng)
        return wo, np.full(n, self.rho), np.ones(n, dtype=np.int64)


class BeckmannMicrosurface:
    """Mirror microfacets with Beckmann slopes (rms slope m), traced by the Smith random walk
    (Heitz et al. 2016) on a microsurface with uniformly distributed heights: at each step the
    next intersection height is drawn from the Smith ray-surface intersection law, the facet
    normal from the visible-normal distribution, and the ray is mirrored (F = 1).

    masking = "uncorrelated": after each reflection the height is redrawn from the height
      distribution, so masking and shadowing are independent: the single-bounce BRDF is
      exactly D G1(wi) G1(wo) / (4 cos cos) (Smith, separable form).
    masking = "height-correlated": the height is kept: single bounce gives
      D / ((1 + Lambda_i + Lambda_o) 4 cos cos).
    bounces = "single" keeps only rays that escape after exactly one reflection (the others
    get w = 0); "multi" traces to escape (albedo 1 up to rays still inside at max_bounces)."""

    name = "beckmann-microsurface"
    isotropic = True

    def __init__(self, m=0.5, bounces="multi", masking="uncorrelated", max_bounces=64):
        if not m > 0.0:
            raise ValueError(f"m: rms slope must be > 0, got {m}")
        if masking not in ("uncorrelated", "height-correlated"):
            raise ValueError(f"masking: {masking!r} is not one of uncorrelated, height-correlated")
        self.m = float(m)
        self.bounces = _check_mode(bounces)
        self.masking = masking
        self.max_bounces = int(max_bounces)

    def params(self):
        return {"m": self.m, "bounces": self.bounces, "masking": self.masking,
                "max_bounces": self.max_bounces}

    def trace(self, wi, rng):
        n = wi.shape[0]
        d = -np.array(wi, dtype=np.float64)
        c = np.ones(n)                       # C1(height): 1 = above the surface
        wo = np.zeros((n, 3))
        w = np.zeros(n)
        nb = np.zeros(n, dtype=np.int64)
        idx = np.arange(n)
        limit = 1 if self.bounces == "single" else self.max_bounces
        for k in range(limit + 1):
            lam = beckmann_lambda(d[:, 2], self.m)
            u = rng.random(idx.size)
            with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
                c_new = c * np.power(u, -1.0 / lam)
            esc = (d[:, 2] > 0.0) & ~(c_new < 1.0)
            if k > 0:
                wo[idx[esc]] = d[esc]
                w[idx[esc]] = 1.0
                nb[idx[esc]] = k
            keep = ~esc
            if k == limit:
                nb[idx[keep]] = k            # still inside: w stays 0
                break
            idx, d, c = idx[keep], d[keep], np.minimum(c_new[keep], 1.0)
            if idx.size == 0:
                break
            h = sample_beckmann_vndf(-d, self.m, rng)
            d = _reflect(d, h)
            d /= np.linalg.norm(d, axis=-1, keepdims=True)
            if self.masking == "uncorrelated":
                c = rng.random(idx.size)
        return wo, w, nb


class _GrooveTracer:
    """Shared loop of the groove geometries: rays inside a convex 2-D cross-section (u, z)
    extruded along t; subclasses give the wall intersection and normal."""

    def _trace_groove(self, d3, u_axis, t_axis, s0, wall, rng_unused=None):
        n = d3.shape[0]
        du = np.sum(d3 * u_axis, axis=-1)
        dt = np.sum(d3 * t_axis, axis=-1)
        dz = d3[:, 2].copy()
        s = s0.copy()
        z = np.zeros(n)
        last = np.full(n, -1)
        wo = np.zeros((n, 3))
        w = np.zeros(n)
        nb = np.zeros(n, dtype=np.int64)
        idx = np.arange(n)
        state = self._state(idx)
        limit = 1 if self.bounces == "single" else self.max_bounces
        for k in range(limit + 1):
            t_wall, wall_id, nu_, nz_ = wall(state, s, z, du, dz, last)
            with np.errstate(divide="ignore", invalid="ignore"):
                t_top = np.where(dz > 0.0, -z / dz, np.inf)
            esc = (t_top <= t_wall) & (dz > 0.0)
            if k > 0:
                e = idx[esc]
                wo[e] = (du[esc, None] * u_axis[e] + dt[esc, None] * t_axis[e]
                         + dz[esc, None] * np.array([0.0, 0.0, 1.0]))
                w[e] = self.reflectance ** k
                nb[e] = k
            keep = ~esc
            if k == limit:
                nb[idx[keep]] = k
                break
            sel = np.nonzero(keep)[0]
            idx = idx[sel]
            if idx.size == 0:
                break
            tw = t_wall[sel]
            s = s[sel] + tw * du[sel]
            z = z[sel] + tw * dz[sel]
            du, dz, dt = du[sel], dz[sel], dt[sel]
            nu_, nz_ = nu_[sel], nz_[sel]
            last = wall_id[sel]
            state = self._select(state, sel)
            dot = du * nu_ + dz * nz_
            du = du - 2.0 * dot * nu_
            dz = dz - 2.0 * dot * nz_
        wo /= np.where(w > 0.0, np.linalg.norm(wo, axis=-1), 1.0)[:, None]
        return wo, w, nb

    @staticmethod
    def _select(state, sel):
        return {k: v[sel] for k, v in state.items()}


class VGrooves(_GrooveTracer):
    """Symmetric V-grooves with mirror facets; groove facet normals h drawn from D(h) (N.h)
    (Beckmann, rms slope m), groove axis perpendicular to N and h, groove orientations
    isotropic.  Each ray enters one groove (footprint s in [-1, 1], rims at z = 0) with
    probability proportional to its projected area and is traced in the groove's
    cross-section.  Single bounce: exactly D G_vcavity / (4 cos cos), F = 1 (the V-cavity
    G of Torrance-Sparrow / Cook-Torrance).  reflectance < 1 scales each bounce."""

    name = "v-grooves"
    isotropic = True

    def __init__(self, m=0.5, bounces="multi", reflectance=1.0, max_bounces=64):
        if not m > 0.0:
            raise ValueError(f"m: rms slope must be > 0, got {m}")
        self.m = float(m)
        self.bounces = _check_mode(bounces)
        self.reflectance = float(reflectance)
        self.max_bounces = int(max_bounces)

    def params(self):
        return {"m": self.m, "bounces": self.bounces, "reflectance": self.reflectance,
                "max_bounces": self.max_bounces}

    def _state(self, idx):
        return {"sa": self._sa[idx], "ca": self._ca[idx]}

    def _wall(self, st, s, z, du, dz, last):
        sa, ca = st["sa"], st["ca"]
        # wall A through (-1, 0), normal (sa, ca); wall B through (1, 0), normal (-sa, ca)
        ga = (s + 1.0) * sa + z * ca
        gb = (1.0 - s) * sa + z * ca
        ra = du * sa + dz * ca
        rb = -du * sa + dz * ca
        with np.errstate(divide="ignore", invalid="ignore"):
            ta = np.where((ra < 0.0) & (last != 0), np.maximum(-ga / ra, 0.0), np.inf)
            tb = np.where((rb < 0.0) & (last != 1), np.maximum(-gb / rb, 0.0), np.inf)
        hit_a = ta <= tb
        t = np.where(hit_a, ta, tb)
        return t, np.where(hit_a, 0, 1), np.where(hit_a, sa, -sa), ca

    def trace(self, wi, rng):
        n = wi.shape[0]
        h = sample_beckmann_normals(n, self.m, rng)
        hxy = np.hypot(h[:, 0], h[:, 1])
        ok = hxy > 1e-300
        ux = np.where(ok, h[:, 0] / np.where(ok, hxy, 1.0), 1.0)
        uy = np.where(ok, h[:, 1] / np.where(ok, hxy, 1.0), 0.0)
        u_axis = np.stack([ux, uy, np.zeros(n)], axis=-1)
        t_axis = np.stack([-uy, ux, np.zeros(n)], axis=-1)
        self._sa, self._ca = hxy, h[:, 2]          # sin, cos of the facet tilt
        s0 = 2.0 * rng.random(n) - 1.0
        try:
            return self._trace_groove(-np.asarray(wi, float), u_axis, t_axis, s0, self._wall)
        finally:
            del self._sa, self._ca


class BrushedMetal(_GrooveTracer):
    """Brushed metal: parallel grooves along the x axis whose cross-section (y, z) is a circular
    arc of chord 2 and depth ``depth`` (sagitta), mirror walls of reflectance ``reflectance``
    per bounce.  Anisotropic; no closed form with multiple bounces.  ``jitter`` in [0, 1)
    draws each groove's depth uniformly from depth*(1 - jitter .. 1)."""

    name = "brushed-metal"
    isotropic = False

    def __init__(self, depth=0.3, reflectance=0.95, jitter=0.5, bounces="multi", max_bounces=64):
        if not 0.0 < depth <= 1.0:
            raise ValueError(f"depth: must be in (0, 1] (1 = half cylinder), got {depth}")
        if not 0.0 <= jitter < 1.0:
            raise ValueError(f"jitter: must be in [0, 1), got {jitter}")
        self.depth = float(depth)
        self.reflectance = float(reflectance)
        self.jitter = float(jitter)
        self.bounces = _check_mode(bounces)
        self.max_bounces = int(max_bounces)

    def params(self):
        return {"depth": self.depth, "reflectance": self.reflectance, "jitter": self.jitter,
                "bounces": self.bounces, "max_bounces": self.max_bounces}

    def _state(self, idx):
        return {"R": self._R[idx], "zc": self._zc[idx]}

    @staticmethod
    def _wall(st, s, z, du, dz, last):
        R, zc = st["R"], st["zc"]
        # inside the circle |(s, z - zc)| < R: exit root of |p + t d|^2 = R^2
        py = z - zc
        a = du * du + dz * dz
        b = s * du + py * dz
        cc = s * s + py * py - R * R
        disc = np.maximum(b * b - a * cc, 0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(a > 0.0, (-b + np.sqrt(disc)) / a, np.inf)
        t = np.maximum(t, 0.0)
        hs = s + t * du
        hz = z + t * dz - zc
        return t, np.zeros_like(last), -hs / R, -hz / R

    def trace(self, wi, rng):
        n = wi.shape[0]
        depth = self.depth * (1.0 - self.jitter * rng.random(n))
        R = (1.0 + depth * depth) / (2.0 * depth)
        self._R, self._zc = R, R - depth           # circle centre (0, zc), rims at (+-1, 0)
        u_axis = np.tile([0.0, 1.0, 0.0], (n, 1))  # across the grooves
        t_axis = np.tile([1.0, 0.0, 0.0], (n, 1))  # along the grooves
        s0 = 2.0 * rng.random(n) - 1.0
        try:
            return self._trace_groove(-np.asarray(wi, float), u_axis, t_axis, s0, self._wall)
        finally:
            del self._R, self._zc


GEOMETRIES = {g.name: g for g in (LambertPlane, BeckmannMicrosurface, VGrooves, BrushedMetal)}


def make_geometry(name, **params):
    """Geometry instance from its name (``GEOMETRIES``) and keyword parameters."""
    if name not in GEOMETRIES:
        raise ValueError(f"geometry: {name!r} is not one of {', '.join(GEOMETRIES)}")
    cls = GEOMETRIES[name]
    known = tuple(cls().params())
    unknown = [k for k in params if k not in known]
    if unknown:
        raise ValueError(f"{name}: unknown parameter {unknown[0]!r}; it takes "
                         f"{', '.join(known)}")
    return cls(**params)

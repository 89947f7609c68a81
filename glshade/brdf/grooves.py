"""Groove micro-geometries, traced exactly in their 2-D cross-section: symmetric V-grooves
(closed form: the V-cavity G) and brushed metal (parallel circular-arc grooves, anisotropic).
See :mod:`glshade.brdf.micro` for the ``trace(wi, rng) -> (wo, w, bounces)`` protocol."""
from __future__ import annotations

from typing import Any

import numpy as np

from glshade.brdf.sampling import (
    BOUNCES_HELP,
    MAX_BOUNCES_HELP,
    check_mode,
    sample_beckmann_normals,
)
from glshade.model.material import check_brdf_parameter


class GrooveTracer:
    """Shared loop of the groove geometries: rays inside a convex 2-D cross-section (u, z)
    extruded along t; subclasses give the wall intersection and normal (and set the
    attributes below)."""

    bounces: str          # "single" or "multi"
    max_bounces: int
    reflectance: float    # per bounce

    def _state(self, idx: np.ndarray) -> Any:
        """Per-ray state of the rays ``idx`` that the subclass's wall function reads."""
        raise NotImplementedError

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


class VGrooves(GrooveTracer):
    """Symmetric V-grooves with mirror facets; groove facet normals h drawn from D(h) (N.h)
    (Beckmann, rms slope m), groove axis perpendicular to N and h, groove orientations
    isotropic.  Each ray enters one groove (footprint s in [-1, 1], rims at z = 0) with
    probability proportional to its projected area and is traced in the groove's
    cross-section.  Single bounce: exactly D G_vcavity / (4 cos cos), F = 1 (the V-cavity
    G of Torrance-Sparrow / Cook-Torrance).  reflectance < 1 scales each bounce."""

    name = "v-grooves"
    isotropic = True
    param_help = {"m": "rms slope of the groove facets (Beckmann), >= 1e-3",
                  "bounces": BOUNCES_HELP,
                  "reflectance": "mirror reflectance per bounce, in [0, 1]",
                  "max_bounces": MAX_BOUNCES_HELP}

    def __init__(self, m=0.5, bounces="multi", reflectance=1.0, max_bounces=64):
        self.m = check_brdf_parameter("m", m)   # the rule Material's roughness follows
        self.bounces = check_mode(bounces)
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


class BrushedMetal(GrooveTracer):
    """Brushed metal: parallel grooves along the x axis whose cross-section (y, z) is a circular
    arc of chord 2 and depth ``depth`` (sagitta), mirror walls of reflectance ``reflectance``
    per bounce.  Anisotropic; no closed form with multiple bounces.  ``jitter`` in [0, 1)
    draws each groove's depth uniformly from depth*(1 - jitter .. 1)."""

    name = "brushed-metal"
    isotropic = False
    param_help = {"depth": "groove depth (sagitta) over its half-width, in (0, 1]",
                  "reflectance": "mirror reflectance per bounce, in [0, 1]",
                  "jitter": "each groove's depth is drawn from depth*(1 - jitter .. 1), "
                            "in [0, 1)",
                  "bounces": BOUNCES_HELP,
                  "max_bounces": MAX_BOUNCES_HELP}

    def __init__(self, depth=0.3, reflectance=0.95, jitter=0.5, bounces="multi", max_bounces=64):
        if not 0.0 < depth <= 1.0:
            raise ValueError(f"depth: must be in (0, 1] (1 = half cylinder), got {depth}")
        if not 0.0 <= jitter < 1.0:
            raise ValueError(f"jitter: must be in [0, 1), got {jitter}")
        self.depth = float(depth)
        self.reflectance = float(reflectance)
        self.jitter = float(jitter)
        self.bounces = check_mode(bounces)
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

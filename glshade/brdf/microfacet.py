"""Micro-geometries with a closed-form answer and no explicit geometry: the Lambertian plane
and the Beckmann mirror microsurface (Smith random walk).  See :mod:`glshade.brdf.micro` for
the ``trace(wi, rng) -> (wo, w, bounces)`` protocol."""
from __future__ import annotations

import numpy as np

from glshade.brdf.analytic import beckmann_lambda
from glshade.brdf.sampling import (
    BOUNCES_HELP,
    MAX_BOUNCES_HELP,
    check_mode,
    reflect,
    sample_beckmann_vndf,
    sample_cosine,
)
from glshade.model.material import check_brdf_parameter


class LambertPlane:
    """A flat Lambertian plane of albedo rho: every ray reflects once, wo ~ cos/pi, w = rho.
    Answer: f = rho/pi, C = (rho/pi) a a^T with a_j = int_H Y_j cos dw."""

    name = "lambert-plane"
    isotropic = True
    param_help = {"rho": "albedo, in [0, 1]"}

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
    param_help = {"m": "rms slope (Beckmann roughness), >= 1e-3",
                  "bounces": BOUNCES_HELP,
                  "masking": "uncorrelated (Smith, separable) or height-correlated",
                  "max_bounces": MAX_BOUNCES_HELP}

    def __init__(self, m=0.5, bounces="multi", masking="uncorrelated", max_bounces=64):
        if masking not in ("uncorrelated", "height-correlated"):
            raise ValueError(f"masking: {masking!r} is not one of uncorrelated, height-correlated")
        self.m = check_brdf_parameter("m", m)   # the rule Material's roughness follows
        self.bounces = check_mode(bounces)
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
            d = reflect(d, h)
            d /= np.linalg.norm(d, axis=-1, keepdims=True)
            if self.masking == "uncorrelated":
                c = rng.random(idx.size)
        return wo, w, nb

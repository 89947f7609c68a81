"""Sampling helpers of the micro-geometries (:mod:`glshade.brdf.micro`): cosine-weighted
directions, Beckmann normals and visible normals, mirror reflection.  float64 NumPy, (n, 3)
unit vectors in the local frame N = +z."""
from __future__ import annotations

import numpy as np

from glshade.brdf.analytic import ndtr, npdf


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


def reflect(d, n):
    """Mirror the travel direction d (n, 3) about unit normals n (n, 3)."""
    return d - 2.0 * np.sum(d * n, axis=-1, keepdims=True) * n


BOUNCES_HELP = "single (one reflection counts) or multi (traced until the ray escapes)"
MAX_BOUNCES_HELP = "with bounces=multi: reflections traced before a ray counts as lost"


def check_mode(bounces):
    """``bounces`` if it is "single" or "multi", else ValueError naming the field."""
    if bounces not in ("single", "multi"):
        raise ValueError(f"bounces: {bounces!r} is not one of single, multi")
    return bounces

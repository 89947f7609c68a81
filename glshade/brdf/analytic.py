"""Closed-form BRDFs and special functions the gonioreflectometer is checked against.

float64 NumPy only (no SciPy).  Conventions as ``glshade.brdf``: ``wi`` (toward the light) and
``wo`` (toward the eye) are unit vectors (..., 3) pointing away from the surface, N = +z (the
local frame); every BRDF returns (...,) in 1/sr and is 0 unless wi_z > 0 and wo_z > 0.
``m`` is the Beckmann rms slope (glshade's ``roughness``); D is the *normalised* Beckmann
distribution exp(-tan^2/m^2) / (pi m^2 cos^4), so int D (N.H) dwh = 1 and the microfacet
BRDF is F D G / (4 (N.wi)(N.wo)).

Masking-shadowing G (``g=``):
  "smith"             Smith, uncorrelated (separable) G1(wi) G1(wo), G1 = 1/(1 + Lambda)
  "smith-correlated"  Smith, height-correlated 1/(1 + Lambda(wi) + Lambda(wo))
  "v-cavity"          Torrance-Sparrow / Cook-Torrance
                      min(1, 2(N.H)(N.wo)/(wo.H), 2(N.H)(N.wi)/(wi.H))
with the Beckmann Lambda(theta) = (erf(a) - 1)/2 + exp(-a^2)/(2 a sqrt(pi)), a = cot(theta)/m.
"""
from __future__ import annotations

import numpy as np

SQRT_PI = np.sqrt(np.pi)
INV_SQRT_2PI = 1.0 / np.sqrt(2.0 * np.pi)

# --------------------------------------------------------------------------- special functions


def _erf_series(x):
    """erf(x) = 2/sqrt(pi) exp(-x^2) sum_n 2^n x^(2n+1) / (1*3*...*(2n+1)); all terms >= 0
    for x >= 0 (no cancellation).  48 terms: relative error < 1e-15 for |x| <= 2.5."""
    x2 = 2.0 * x * x
    term = x.copy()
    total = x.copy()
    for n in range(1, 48):
        term = term * x2 / (2 * n + 1)
        total = total + term
        if n % 6 == 0 and term.size and np.max(term / np.maximum(total, 1e-300)) < 1e-17:
            break
    return 2.0 / SQRT_PI * np.exp(-x * x) * total


def _erfc_cf(x):
    """erfc(x) for x >= 2.5 by the Laplace continued fraction
    erfc(x) = exp(-x^2)/sqrt(pi) / (x + (1/2)/(x + 1/(x + (3/2)/(x + ...)))), 90 levels."""
    f = x.copy()
    for k in range(90, 0, -1):
        f = x + (0.5 * k) / f
    return np.exp(-x * x) / (SQRT_PI * f)


def erfc(x):
    """Complementary error function, vectorised, relative error ~1e-14 (x >= 0 tail exact in
    relative terms down to the float64 underflow)."""
    x = np.asarray(x, dtype=np.float64)
    a = np.abs(x)
    out = np.empty_like(a)
    small = a < 2.5
    out[small] = 1.0 - _erf_series(a[small])
    out[~small] = _erfc_cf(a[~small])
    return np.where(x < 0.0, 2.0 - out, out)


def erf(x):
    """Error function, vectorised (absolute error ~1e-16)."""
    x = np.asarray(x, dtype=np.float64)
    a = np.abs(x)
    out = np.empty_like(a)
    small = a < 2.5
    out[small] = _erf_series(a[small])
    out[~small] = 1.0 - _erfc_cf(a[~small])
    return np.sign(x) * out


def ndtr(t):
    """Standard normal CDF Phi(t) = erfc(-t/sqrt 2)/2, accurate in relative terms in the lower
    tail."""
    return 0.5 * erfc(-np.asarray(t, dtype=np.float64) / np.sqrt(2.0))


def npdf(t):
    """Standard normal density."""
    t = np.asarray(t, dtype=np.float64)
    return INV_SQRT_2PI * np.exp(-0.5 * t * t)


# --------------------------------------------------------------------------- microfacet terms


def beckmann_D(cos_h, m):
    """Normalised Beckmann distribution (glshade.brdf.beckmann), (...,) in 1/sr; 0 for
    cos_h <= 0."""
    c2 = np.square(np.asarray(cos_h, dtype=np.float64))
    ok = np.asarray(cos_h) > 0.0
    c2 = np.where(ok, c2, 1.0)
    d = np.exp((c2 - 1.0) / (m * m * c2)) / (np.pi * m * m * c2 * c2)
    return np.where(ok, d, 0.0)


def beckmann_lambda(cos_theta, m):
    """Smith Lambda of the Beckmann distribution for a direction at cos_theta > 0 (...,).

    Lambda = (exp(-a^2)/(a sqrt(pi)) - erfc(a)) / 2 with a = cos/(m sin); 0 at cos = 1,
    +inf at cos = 0.  Negative cos_theta gives the signed value -1 - Lambda(-cos_theta) used
    for downward rays by the Smith random walk."""
    c = np.asarray(cos_theta, dtype=np.float64)
    ca = np.clip(np.abs(c), 0.0, 1.0)
    s = np.sqrt(np.maximum(1.0 - ca * ca, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        a = ca / (m * s)
        lam = 0.5 * (np.exp(-a * a) / (a * SQRT_PI) - erfc(a))
    lam = np.where(s == 0.0, 0.0, lam)
    lam = np.where(ca == 0.0, np.inf, lam)
    lam = np.where(a > 26.0, 0.0, np.maximum(lam, 0.0))   # exp(-676) underflows; lam < 1e-290
    return np.where(c < 0.0, -1.0 - lam, lam)


def smith_G1(cos_theta, m):
    """Smith masking 1 / (1 + Lambda) (Beckmann), (...,); 0 for cos_theta <= 0."""
    c = np.asarray(cos_theta, dtype=np.float64)
    lam = beckmann_lambda(np.abs(c), m)
    return np.where(c > 0.0, 1.0 / (1.0 + lam), 0.0)


def _half(wi, wo):
    h = np.asarray(wi, float) + np.asarray(wo, float)
    n = np.linalg.norm(h, axis=-1, keepdims=True)
    return h / np.where(n > 0.0, n, 1.0)


def vcavity_G(wi, wo, h):
    """min(1, 2(N.H)(N.wo)/(wo.H), 2(N.H)(N.wi)/(wi.H)) with N = +z, (...,)."""
    nh = h[..., 2]
    oh = np.sum(wo * h, axis=-1)
    ih = np.sum(wi * h, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.minimum(1.0, np.minimum(2.0 * nh * wo[..., 2] / oh, 2.0 * nh * wi[..., 2] / ih))
    return np.where((oh > 0.0) & (ih > 0.0), np.maximum(g, 0.0), 0.0)


def microfacet(wi, wo, m=0.3, g="smith"):
    """Mirror-microfacet BRDF D G / (4 (N.wi)(N.wo)), F = 1 (white-furnace form), (...,)."""
    wi = np.asarray(wi, dtype=np.float64)
    wo = np.asarray(wo, dtype=np.float64)
    ci, co = wi[..., 2], wo[..., 2]
    h = _half(wi, wo)
    d = beckmann_D(h[..., 2], m)
    if g == "smith":
        gg = smith_G1(ci, m) * smith_G1(co, m)
    elif g == "smith-correlated":
        gg = 1.0 / (1.0 + beckmann_lambda(np.abs(ci), m) + beckmann_lambda(np.abs(co), m))
    elif g == "v-cavity":
        gg = vcavity_G(wi, wo, h)
    else:
        raise ValueError(f"g: {g!r} is not one of smith, smith-correlated, v-cavity")
    ok = (ci > 0.0) & (co > 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        f = d * gg / (4.0 * ci * co)
    return np.where(ok, np.nan_to_num(f, nan=0.0, posinf=0.0), 0.0)


def cook_torrance(wi, wo, kd=0.0, ks=1.0, m=0.3, g="v-cavity"):
    """kd/pi + ks * D G / (4 (N.wi)(N.wo)), F = 1; g = "v-cavity" is glshade's Cook-Torrance G."""
    wi = np.asarray(wi, dtype=np.float64)
    wo = np.asarray(wo, dtype=np.float64)
    ok = (wi[..., 2] > 0.0) & (wo[..., 2] > 0.0)
    return np.where(ok, kd / np.pi + ks * microfacet(wi, wo, m, g), 0.0)


def lambert(wi, wo, kd=1.0):
    """kd / pi for both directions above the surface, else 0 (...,)."""
    wi = np.asarray(wi, dtype=np.float64)
    wo = np.asarray(wo, dtype=np.float64)
    ok = (wi[..., 2] > 0.0) & (wo[..., 2] > 0.0)
    return np.where(ok, kd / np.pi, 0.0)


def blinn(wi, wo, kd=0.0, ks=1.0, ns=32.0):
    """Normalised (reciprocal) Blinn-Phong kd/pi + ks (ns+8)/(8 pi) max(N.H, 0)^ns, (...,).

    glshade.brdf.normalized_blinn_phong; the reciprocal form is used because the MERL table
    folds phi_d by reciprocity."""
    wi = np.asarray(wi, dtype=np.float64)
    wo = np.asarray(wo, dtype=np.float64)
    ok = (wi[..., 2] > 0.0) & (wo[..., 2] > 0.0)
    nh = np.maximum(_half(wi, wo)[..., 2], 0.0)
    return np.where(ok, kd / np.pi + ks * (ns + 8.0) / (8.0 * np.pi) * nh ** ns, 0.0)


"""Real orthonormal spherical harmonics, float64 NumPy, vectorised.

Convention.  Directions are unit vectors (..., 3), z = the surface normal (the local frame of
``glshade.brdf``).  With z = cos(theta) and x + iy = sin(theta) e^{i phi}:

    Y_l0      = P_l^0(z)
    Y_lm      = sqrt(2) P_l^m(z) cos(m phi)      (m > 0)
    Y_l,-m    = sqrt(2) P_l^m(z) sin(m phi)      (m > 0)

where P_l^m is the associated Legendre function *normalised* so that
int_{-1}^{1} P_l^m(z)^2 dz = 1 / (2 pi), i.e.  P_l^m = sqrt((2l+1)/(4 pi) (l-m)!/(l+m)!) P_lm,
**without** the Condon-Shortley phase (-1)^m.  So Y_1,-1, Y_10, Y_11 = sqrt(3/(4 pi)) (y, z, x),
and the Y_k are orthonormal over the sphere: int Y_j Y_k dw = delta_jk.

Flat index: k = l (l + 1) + m, 0 <= l <= L, -l <= m <= l; (L + 1)^2 functions up to band L.

The sin^m(theta) cos/sin(m phi) factors are computed as Re/Im (x + iy)^m (no atan2, smooth at
the poles); the m-part of P_l^m is computed by the usual stable three-term recurrence in l.

Isotropic (reduced) form, used for the BRDF matrix of a surface that is invariant under
rotations about z and under the mirror phi -> -phi: C[(l,m),(l',m')] = 0 unless m' = m,
and C[(l,m),(l',m)] = C[(l,-m),(l',-m)] = B_|m|[l-|m|, l'-|m|].  Stored as the blocks
B_0, B_1, ..., B_L with B_m of shape (L+1-m, L+1-m) (rows: l = m..L on the incident side,
columns: l' = m..L on the exitant side), concatenated row-major into one flat vector of
length sum_{m=0}^{L} (L+1-m)^2  (:func:`iso_size`; 165 at L = 4, 1785 at L = 16 -- only the
|m| >= 0 blocks are kept, since the -m block equals the +m block).  :func:`iso_to_full`
expands it, :func:`full_to_iso` projects a full matrix onto it (averaging the +m and -m
blocks, dropping everything else).
"""
from __future__ import annotations

from typing import Any

import numpy as np

__all__ = [
    "n_coeffs", "sh_index", "sh_lm", "sh_eval", "legendre_normalized", "zonal_eval",
    "iso_size", "iso_offsets", "iso_block", "iso_to_full", "full_to_iso",
    "sphere_quadrature", "hemisphere_cos_moments",
]


def n_coeffs(L):
    """(L + 1)^2, the number of real SH functions of bands 0..L."""
    L = int(L)
    if L < 0:
        raise ValueError(f"L: band limit must be >= 0, got {L}")
    return (L + 1) ** 2


def sh_index(l, m):
    """Flat index k = l (l + 1) + m of Y_lm (scalars or arrays); requires |m| <= l."""
    l = np.asarray(l)
    m = np.asarray(m)
    if np.any(np.abs(m) > l) or np.any(l < 0):
        raise ValueError("sh_index: need l >= 0 and |m| <= l")
    k = l * (l + 1) + m
    return int(k) if k.ndim == 0 else k


def sh_lm(k):
    """(l, m) of flat index k (scalar or array): l = floor(sqrt(k)), m = k - l (l + 1)."""
    k = np.asarray(k)
    if np.any(k < 0):
        raise ValueError("sh_lm: k must be >= 0")
    l = np.floor(np.sqrt(k + 0.5)).astype(np.int64)
    m = k - l * (l + 1)
    if k.ndim == 0:
        return int(l), int(m)
    return l, m


def pmm_reduced(z, L):
    """``p[l][m] = P_l^m(z) / sin^m(theta)`` for 0 <= m <= l <= L, each (...,) (list of lists).

    Recurrences (normalised, no Condon-Shortley phase):
      p_mm     = sqrt(1/(4 pi) prod_{k=1}^m (2k+1)/(2k))
      p_m+1,m  = sqrt(2m+3) z p_mm
      p_lm     = a_lm (z p_l-1,m - b_lm p_l-2,m),
      a_lm = sqrt((4l^2-1)/(l^2-m^2)),  b_lm = sqrt(((l-1)^2-m^2)/(4(l-1)^2-1)).
    """
    z = np.asarray(z, dtype=np.float64)
    p: list[list[Any]] = [[None] * (L + 1) for _ in range(L + 1)]
    pmm = np.sqrt(1.0 / (4.0 * np.pi))
    for m in range(L + 1):
        if m > 0:
            pmm *= np.sqrt((2.0 * m + 1.0) / (2.0 * m))
        p[m][m] = np.full(z.shape, pmm)
        if m + 1 <= L:
            p[m + 1][m] = np.sqrt(2.0 * m + 3.0) * z * pmm
        for l in range(m + 2, L + 1):
            a = np.sqrt((4.0 * l * l - 1.0) / (l * l - m * m))
            b = np.sqrt(((l - 1.0) ** 2 - m * m) / (4.0 * (l - 1.0) ** 2 - 1.0))
            p[l][m] = a * (z * p[l - 1][m] - b * p[l - 2][m])
    return p


def _cs_powers(x, y, L):
    """c[m], s[m] = Re, Im (x + i y)^m for m = 0..L (lists of (...,) arrays)."""
    c = [np.ones_like(x)]
    s = [np.zeros_like(x)]
    for m in range(1, L + 1):
        c.append(c[m - 1] * x - s[m - 1] * y)
        s.append(s[m - 1] * x + c[m - 1] * y)
    return c, s


def sh_eval(dirs, L):
    """Real orthonormal SH Y_k(dirs), k = 0..(L+1)^2 - 1: dirs (..., 3) unit -> (..., (L+1)^2)."""
    d = np.asarray(dirs, dtype=np.float64)
    if d.shape[-1] != 3:
        raise ValueError(f"sh_eval: dirs must have shape (..., 3), got {d.shape}")
    L = int(L)
    n_coeffs(L)
    x, y, z = d[..., 0], d[..., 1], d[..., 2]
    p = pmm_reduced(z, L)
    c, s = _cs_powers(x, y, L)
    out = np.empty(d.shape[:-1] + ((L + 1) ** 2,), dtype=np.float64)
    r2 = np.sqrt(2.0)
    for l in range(L + 1):
        base = l * (l + 1)
        out[..., base] = p[l][0]
        for m in range(1, l + 1):
            out[..., base + m] = r2 * p[l][m] * c[m]
            out[..., base - m] = r2 * p[l][m] * s[m]
    return out


def legendre_normalized(z, L, sin_theta=None):
    """Normalised P_l^m(z) (including the sin^m factor), as a list over m = 0..L of arrays
    (..., L + 1 - m) holding l = m..L.  ``sin_theta`` defaults to sqrt(1 - z^2).

    Y_l0 = P_l^0 and, for m > 0, Y_l,+-m = sqrt(2) P_l^m cos/sin(m phi)."""
    z = np.asarray(z, dtype=np.float64)
    st = np.sqrt(np.maximum(1.0 - z * z, 0.0)) if sin_theta is None else np.asarray(sin_theta)
    p = pmm_reduced(z, L)
    out = []
    sm = np.ones_like(z)
    for m in range(L + 1):
        if m > 0:
            sm = sm * st
        out.append(np.stack([p[l][m] * sm for l in range(m, L + 1)], axis=-1))
    return out


def zonal_eval(z, L):
    """Zonal harmonics Y_l0(z) = sqrt((2l+1)/(4 pi)) P_l(z), (..., L + 1) (m = 0 recurrence
    only: l P_l = (2l - 1) z P_l-1 - (l - 1) P_l-2)."""
    z = np.asarray(z, dtype=np.float64)
    out = np.empty(z.shape + (L + 1,))
    p0, p1 = np.ones_like(z), z
    out[..., 0] = p0
    if L >= 1:
        out[..., 1] = p1
    for l in range(2, L + 1):
        p0, p1 = p1, ((2 * l - 1) * z * p1 - (l - 1) * p0) / l
        out[..., l] = p1
    return out * np.sqrt((2 * np.arange(L + 1) + 1) / (4 * np.pi))


def iso_size(L):
    """Length of the isotropic packed vector: sum_{m=0}^{L} (L + 1 - m)^2."""
    return sum((L + 1 - m) ** 2 for m in range(L + 1))


def iso_offsets(L):
    """Start offset of block B_m in the packed vector, m = 0..L+1 (last = total length)."""
    off = [0]
    for m in range(L + 1):
        off.append(off[-1] + (L + 1 - m) ** 2)
    return off


def iso_block(packed, L, m):
    """Block B_m (L+1-m, L+1-m) of a packed isotropic vector (a view)."""
    off = iso_offsets(L)
    n = L + 1 - m
    return np.asarray(packed)[off[m]:off[m + 1]].reshape(n, n)


def iso_to_full(packed, L):
    """Expand a packed isotropic vector to the full ((L+1)^2, (L+1)^2) matrix."""
    packed = np.asarray(packed, dtype=np.float64)
    if packed.shape != (iso_size(L),):
        raise ValueError(f"iso_to_full: expected shape ({iso_size(L)},), got {packed.shape}")
    n = (L + 1) ** 2
    full = np.zeros((n, n))
    for m in range(L + 1):
        b = iso_block(packed, L, m)
        ls = np.arange(m, L + 1)
        for sign in ((1,) if m == 0 else (1, -1)):
            idx = ls * (ls + 1) + sign * m
            full[np.ix_(idx, idx)] = b
    return full


def full_to_iso(full, L):
    """Project a full matrix on the isotropic form (mean of the +m and -m blocks)."""
    full = np.asarray(full, dtype=np.float64)
    n = (L + 1) ** 2
    if full.shape != (n, n):
        raise ValueError(f"full_to_iso: expected shape ({n}, {n}), got {full.shape}")
    out = []
    for m in range(L + 1):
        ls = np.arange(m, L + 1)
        blocks = []
        for sign in ((1,) if m == 0 else (1, -1)):
            idx = ls * (ls + 1) + sign * m
            blocks.append(full[np.ix_(idx, idx)])
        out.append(np.mean(blocks, axis=0).ravel())
    return np.concatenate(out)


def gauss_legendre(n, a=-1.0, b=1.0):
    """n-point Gauss-Legendre nodes and weights on [a, b]."""
    x, w = np.polynomial.legendre.leggauss(int(n))
    return 0.5 * (b - a) * x + 0.5 * (b + a), 0.5 * (b - a) * w


def sphere_quadrature(n_theta, n_phi=None):
    """Product rule on the sphere: Gauss-Legendre in z, uniform in phi.

    Returns (dirs (n_theta*n_phi, 3), weights (n_theta*n_phi,)); exact for spherical
    polynomials of degree <= min(2 n_theta - 1, n_phi - 1)."""
    n_phi = 2 * n_theta if n_phi is None else int(n_phi)
    z, wz = gauss_legendre(n_theta)
    phi = (np.arange(n_phi) + 0.5) * (2.0 * np.pi / n_phi)
    zz, pp = np.meshgrid(z, phi, indexing="ij")
    s = np.sqrt(1.0 - zz * zz)
    dirs = np.stack([s * np.cos(pp), s * np.sin(pp), zz], axis=-1).reshape(-1, 3)
    w = np.repeat(wz, n_phi) * (2.0 * np.pi / n_phi)
    return dirs, w


def hemisphere_cos_moments(L, n=256):
    """a_l = int_{H+} Y_l0(w) cos(theta) dw = 2 pi int_0^1 Y_l0(z) z dz, l = 0..L (L+1,).

    (The m != 0 moments vanish.)  Gauss-Legendre on [0, 1] with n nodes: exact for
    n > (L + 1) / 2 since the integrand is a polynomial of degree L + 1."""
    z, w = gauss_legendre(n, 0.0, 1.0)
    return 2.0 * np.pi * (zonal_eval(z, L) * (w * z)[:, None]).sum(axis=0)

"""The MERL BRDF ``.binary`` format (Matusik et al. 2003), float64 NumPy: coordinates, bins,
lookup, tabulation (the file I/O, re-exported here, is :mod:`glshade.io.merlfile`).
No MERL data is shipped; tests use tables written from analytic BRDFs.

File layout: three little-endian int32 dims (90, 90, 180), then 3 * 1 458 000 little-endian
float64 values, channel-planar (all red, then all green, then all blue).  Within a channel the
value of bin (i_th, i_td, i_pd) is at i_pd + 180 i_td + 16200 i_th, i.e. a C-order array
[theta_h, theta_d, phi_d] of shape (90, 90, 180).  Physical value (1/sr) = raw * scale with
scale = (1/1500, 1.15/1500, 1.66/1500) for (R, G, B); a negative raw value means "no data"
(below the horizon / not measured) and evaluates to 0.  34 992 012 bytes per file.

Lookup (nearest neighbour, Rusinkiewicz half/difference coordinates, as MERL's BRDFRead.cpp):
h = normalize(wi + wo), theta_h = acos h_z, phi_h = atan2(h_y, h_x); d = wi rotated by -phi_h
about z, then by -theta_h about y; theta_d = acos d_z, phi_d = atan2(d_y, d_x).
  i_th = floor(90 sqrt(theta_h / (pi/2)))     clamped to [0, 89]   (0 for theta_h <= 0)
  i_td = floor(90 theta_d / (pi/2))           clamped to [0, 89]
  i_pd = floor(180 phi_d / pi)                clamped to [0, 179], phi_d first folded to
                                              [0, pi) by phi_d += pi if phi_d < 0 (reciprocity)
phi_h is ignored (isotropy).  phi_d -> phi_d + pi is the swap wi <-> wo, so only reciprocal
isotropic BRDFs can be stored.

Bin centres used by :func:`tabulate`: theta_h = ((i + 1/2)/90)^2 pi/2, theta_d = (j + 1/2)/90
pi/2, phi_d = (k + 1/2)/180 pi (the centre of each bin in its index coordinate).
"""
from __future__ import annotations

import numpy as np

from glshade.io.merlfile import (  # noqa: F401  # re-exported: the MERL API lives here
    DIMS,
    FILE_BYTES,
    HEADER_BYTES,
    N_BINS,
    NO_DATA,
    SCALE,
    MerlBRDF,
    read_merl,
    write_merl,
)

# --------------------------------------------------------------------------- coordinates


def half_diff(wi, wo):
    """Rusinkiewicz coordinates (theta_h, phi_h, theta_d, phi_d) of unit (..., 3) pairs."""
    wi, wo = np.broadcast_arrays(np.asarray(wi, float), np.asarray(wo, float))
    h = wi + wo
    hn = np.linalg.norm(h, axis=-1, keepdims=True)
    h = np.where(hn > 0.0, h / np.where(hn > 0.0, hn, 1.0), np.array([0.0, 0.0, 1.0]))
    th = np.arccos(np.clip(h[..., 2], -1.0, 1.0))
    ph = np.arctan2(h[..., 1], h[..., 0])
    cp, sp = np.cos(ph), np.sin(ph)
    x = wi[..., 0] * cp + wi[..., 1] * sp             # rotate by -phi_h about z
    y = -wi[..., 0] * sp + wi[..., 1] * cp
    z = wi[..., 2]
    ct, st = np.cos(th), np.sin(th)
    dx = x * ct - z * st                              # rotate by -theta_h about y
    dz = x * st + z * ct
    td = np.arccos(np.clip(dz, -1.0, 1.0))
    pd = np.arctan2(y, dx)
    return th, ph, td, pd


def from_half_diff(theta_h, theta_d, phi_d, phi_h=0.0):
    """(wi, wo), each (..., 3), of half/difference angles (inverse of :func:`half_diff`)."""
    th, td, pd, ph = np.broadcast_arrays(*(np.asarray(a, float)
                                           for a in (theta_h, theta_d, phi_d, phi_h)))
    d = np.stack([np.sin(td) * np.cos(pd), np.sin(td) * np.sin(pd), np.cos(td)], axis=-1)
    ct, st = np.cos(th), np.sin(th)
    x = d[..., 0] * ct + d[..., 2] * st
    z = -d[..., 0] * st + d[..., 2] * ct
    y = d[..., 1]
    cp, sp = np.cos(ph), np.sin(ph)
    wi = np.stack([x * cp - y * sp, x * sp + y * cp, z], axis=-1)
    h = np.stack([st * cp, st * sp, ct], axis=-1)
    wo = 2.0 * np.sum(wi * h, axis=-1, keepdims=True) * h - wi
    return wi, wo


def bin_indices(theta_h, theta_d, phi_d):
    """MERL's nearest-neighbour bin (i_theta_h, i_theta_d, i_phi_d), int arrays."""
    th = np.asarray(theta_h, float)
    x = 90.0 * np.sqrt(np.maximum(th, 0.0) / (0.5 * np.pi))
    ith = np.where(th <= 0.0, 0, np.clip(np.floor(x), 0, 89)).astype(np.int64)
    itd = np.clip(np.floor(np.asarray(theta_d, float) / (0.5 * np.pi) * 90.0), 0, 89)
    pd = np.asarray(phi_d, float)
    pd = np.where(pd < 0.0, pd + np.pi, pd)
    ipd = np.clip(np.floor(pd / np.pi * 180.0), 0, 179)
    return ith, itd.astype(np.int64), ipd.astype(np.int64)


def bin_centres():
    """Centres (theta_h (90,), theta_d (90,), phi_d (180,)) in radians."""
    i = np.arange(90) + 0.5
    return (i / 90.0) ** 2 * (0.5 * np.pi), i / 90.0 * (0.5 * np.pi), \
        (np.arange(180) + 0.5) / 180.0 * np.pi


def bin_edges():
    """Bin edges (theta_h (91,), theta_d (91,), phi_d (181,)) in radians."""
    i = np.arange(91.0)
    return (i / 90.0) ** 2 * (0.5 * np.pi), i / 90.0 * (0.5 * np.pi), \
        np.arange(181.0) / 180.0 * np.pi


# --------------------------------------------------------------------------- tables


def tabulate(f, chunk_bins=16):
    """Sample a BRDF callable f(wi, wo) -> (...,) or (..., 3) (1/sr) at the bin centres ->
    :class:`MerlBRDF`.  Bins whose centre has wi or wo at or below the horizon get
    "no data" (raw -1), as in measured files.  chunk_bins: theta_h bins per call (memory)."""
    th, td, pd = bin_centres()
    raw = np.empty((3,) + DIMS)
    for a in range(0, 90, chunk_bins):
        t_h, t_d, p_d = np.meshgrid(th[a:a + chunk_bins], td, pd, indexing="ij")
        wi, wo = from_half_diff(t_h, t_d, p_d)
        v = np.asarray(f(wi, wo), dtype=np.float64)
        if v.shape == t_h.shape:
            v = np.broadcast_to(v[None], (3,) + v.shape)
        elif v.shape == t_h.shape + (3,):
            v = np.moveaxis(v, -1, 0)
        else:
            raise ValueError(f"tabulate: f returned shape {v.shape}, expected {t_h.shape} "
                             f"or {t_h.shape + (3,)}")
        ok = (wi[..., 2] > 0.0) & (wo[..., 2] > 0.0)
        raw[:, a:a + chunk_bins] = np.where(ok[None], v / SCALE[:, None, None, None], NO_DATA)
    return MerlBRDF(raw=raw)


def evaluate(table, wi, wo):
    """Nearest-neighbour lookup f(wi, wo) (..., 3) in 1/sr (vectorised); 0 where wi_z <= 0,
    wo_z <= 0 or the bin has no data."""
    wi, wo = np.broadcast_arrays(np.asarray(wi, float), np.asarray(wo, float))
    th, _, td, pd = half_diff(wi, wo)
    ith, itd, ipd = bin_indices(th, td, pd)
    flat = (ipd + 180 * itd + 16200 * ith).ravel()
    raw = table.raw.reshape(3, N_BINS)[:, flat]
    v = np.maximum(raw, 0.0) * SCALE[:, None]
    ok = ((wi[..., 2] > 0.0) & (wo[..., 2] > 0.0)).ravel()
    v = np.where(ok[None], v, 0.0)
    return np.moveaxis(v, 0, -1).reshape(wi.shape[:-1] + (3,))


def directional_albedo(table, theta_i, n_theta=64, n_phi=128):
    """int f cos(theta_o) dwo (3,) of a table for incidence theta_i (phi_i = 0), by midpoint
    quadrature over the upper hemisphere (white-furnace check)."""
    t = (np.arange(n_theta) + 0.5) * (0.5 * np.pi / n_theta)
    p = (np.arange(n_phi) + 0.5) * (2.0 * np.pi / n_phi)
    tt, pp = np.meshgrid(t, p, indexing="ij")
    wo = np.stack([np.sin(tt) * np.cos(pp), np.sin(tt) * np.sin(pp), np.cos(tt)], axis=-1)
    wi = np.array([np.sin(theta_i), 0.0, np.cos(theta_i)])
    f = evaluate(table, wi, wo)
    dw = np.sin(tt) * (0.5 * np.pi / n_theta) * (2.0 * np.pi / n_phi)
    return np.sum(f * (np.cos(tt) * dw)[..., None], axis=(0, 1))


def bin_variation(f, wi, wo, points=3):
    """Per-pair quantisation bound of a table tabulated from ``f``: max |f(p) - f(centre)|
    over a points^3 grid of the bin (edges included) that the pair (wi, wo) falls in, (...,)
    or (..., 3) like f.  The nearest-neighbour error |evaluate(tabulate(f)) - f| is below it
    wherever f is monotone along each bin axis (tested for Blinn and Cook-Torrance)."""
    wi, wo = np.broadcast_arrays(np.asarray(wi, float), np.asarray(wo, float))
    th, _, td, pd = half_diff(wi, wo)
    i, j, k = bin_indices(th, td, pd)
    eh, ed, ep = bin_edges()
    ch, cd, cp = bin_centres()
    fc = np.asarray(f(*from_half_diff(ch[i], cd[j], cp[k])), dtype=np.float64)
    var = np.zeros_like(fc)
    g = np.linspace(0.0, 1.0, int(points))
    for a in g:
        for b in g:
            for c in g:
                p = from_half_diff(eh[i] + a * (eh[i + 1] - eh[i]),
                                   ed[j] + b * (ed[j + 1] - ed[j]),
                                   ep[k] + c * (ep[k + 1] - ep[k]))
                var = np.maximum(var, np.abs(np.asarray(f(*p), dtype=np.float64) - fc))
    return var

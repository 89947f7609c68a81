"""Evaluating and baking a simulated SH BRDF matrix (:mod:`glshade.brdf.gonio`): the
band-limited kernel K_L, f = max(K_L, 0) / (cos cos) with the grazing clamp, tables at bin
centres, the azimuthal average and the renderers' table.

Truncating the SH series at band L rings (Gibbs): a sharp lobe such as brushed metal's gets
negative side lobes and bright rings, which a rendered sphere shows as black and white bands.
Every bake into a table (:func:`bake`, :func:`gonio_table`, :func:`anisotropic_table`) therefore
damps band l of both directions by a window factor w_l (:func:`band_window`; default
``BAKE_WINDOW``, the Lanczos sigma factor) and then bounds the energy: where the directional albedo
of the baked f exceeds ``max_albedo`` (at grazing angles, where the band-limited K_L does not
vanish and cos_min bounds the division) f(wi, wo) is divided by max(1, rho(wi), rho(wo)) /
max_albedo, which keeps it reciprocal (:func:`energy_bound`).  The evaluation functions keep
the raw series, which the checks against closed forms compare."""
from __future__ import annotations

import numpy as np

from glshade.brdf import sh
from glshade.brdf.tables import table_from_function
from glshade.model.brdf_aniso import AnisotropicBrdfTable, node_directions

GONIO_TABLE_SHAPE = (32, 32, 64)   # an L <= 16 SH BRDF varies slowly: 32 theta bins suffice
ANISO_NODES = 32                   # 32^4 RGB32F texels: 12 MiB; ~5-7 deg per node step
SH_WINDOWS = ("lanczos", "hann", "none")
BAKE_WINDOW = "lanczos"            # the bakes' default: brushed metal L = 12 rings 10x less
ALBEDO_QUADRATURE = (48, 96)       # Gauss-Legendre cos(theta_o) x uniform phi_o nodes


def band_window(L, window=BAKE_WINDOW) -> np.ndarray:
    """(L + 1,) factor per band l = 0..L, w_0 = 1 (the albedo's mean is kept): "lanczos"
    sinc(l / (L + 1)), "hann" (1 + cos(pi l / (L + 1))) / 2 (stronger damping, wider lobe),
    "none" all ones (the raw truncated series)."""
    x = np.arange(L + 1) / (L + 1.0)
    if window == "lanczos":
        return np.sinc(x)
    if window == "hann":
        return 0.5 * (1.0 + np.cos(np.pi * x))
    if window == "none" or window is None:
        return np.ones(L + 1)
    raise ValueError(f"window: {window!r} is not one of {', '.join(SH_WINDOWS)}")


def windowed(C, L, window=BAKE_WINDOW) -> np.ndarray:
    """The full ((L+1)^2, (L+1)^2) matrix C with C_jk scaled by w_l(j) w_l(k): the kernel
    sum_jk Y_j(wi) C_jk Y_k(wo) band-limited by :func:`band_window` in both directions."""
    w = band_window(L, window)[sh.sh_lm(np.arange((L + 1) ** 2))[0]]
    return np.asarray(C, float) * w[:, None] * w[None, :]


def kernel_from_matrix(C, L, wi, wo):
    """K_L(wi, wo) = Y(wi) C Y(wo)^T for broadcastable (..., 3) direction arrays, (...,)."""
    wi, wo = np.broadcast_arrays(np.asarray(wi, float), np.asarray(wo, float))
    shape = wi.shape[:-1]
    yi = sh.sh_eval(wi.reshape(-1, 3), L)
    yo = sh.sh_eval(wo.reshape(-1, 3), L)
    return np.einsum("nj,jk,nk->n", yi, np.asarray(C), yo).reshape(shape)


def evaluate_matrix(C, L, wi, wo, cos_min=0.05):
    """f(wi, wo) = max(K_L, 0) / (max(cos_i, cos_min) max(cos_o, cos_min)), (...,) in 1/sr.

    0 unless both cosines are > 0.  K_L is clamped at 0 (truncation ringing makes it
    negative in places); cos_min bounds the division at grazing angles, where the
    truncated K_L does not vanish: so f <= max K_L / cos_min^2 everywhere.  f cos(theta_i),
    what a renderer multiplies by the light, is then <= max K_L / cos_min."""
    wi, wo = np.broadcast_arrays(np.asarray(wi, float), np.asarray(wo, float))
    k = np.maximum(kernel_from_matrix(C, L, wi, wo), 0.0)
    ci, co = wi[..., 2], wo[..., 2]
    f = k / (np.maximum(ci, cos_min) * np.maximum(co, cos_min))
    return np.where((ci > 0.0) & (co > 0.0), f, 0.0)


def direction(theta, phi):
    """Unit vectors (..., 3) at polar angle theta and azimuth phi (radians, local frame)."""
    st = np.sin(theta)
    return np.stack([st * np.cos(phi), st * np.sin(phi), np.cos(theta)], axis=-1)


def albedo_at(C, L, dirs, cos_min=0.05, isotropic=False):
    """rho(w) = int f(w, wo) cos(theta_o) dwo of f = :func:`evaluate_matrix` (C full,
    already windowed) for directions ``dirs`` (..., 3), (...,): Gauss-Legendre quadrature
    (``ALBEDO_QUADRATURE``).  isotropic: rho depends on cos(theta) only; computed at 65
    cosines and interpolated linearly."""
    dirs = np.asarray(dirs, float)
    if isotropic:
        c = np.linspace(0.0, 1.0, 65)
        rho = albedo_at(C, L, np.stack([np.sqrt(1.0 - c * c), 0.0 * c, c], -1), cos_min)
        return np.interp(dirs[..., 2], c, rho)
    n_z, n_phi = ALBEDO_QUADRATURE
    z, wz = sh.gauss_legendre(n_z, 0.0, 1.0)
    theta, phi = np.meshgrid(np.arccos(z), (np.arange(n_phi) + 0.5) * (2 * np.pi / n_phi),
                             indexing="ij")
    q = direction(theta, phi).reshape(-1, 3)
    weight = np.repeat(wz, n_phi) * (2.0 * np.pi / n_phi)          # dwo; f below has 1/cos_o
    flat, inverse = np.unique(dirs.reshape(-1, 3), axis=0, return_inverse=True)
    K = np.maximum(sh.sh_eval(flat, L) @ np.asarray(C) @ sh.sh_eval(q, L).T, 0.0)
    co = q[:, 2]
    rho = K @ (weight * co / np.maximum(co, cos_min)) / np.maximum(flat[:, 2], cos_min)
    rho = np.where(flat[:, 2] > 0.0, rho, 0.0)
    return rho[inverse.ravel()].reshape(dirs.shape[:-1])


def energy_bound(rho_i, rho_o, max_albedo=1.0):
    """Factor (broadcast of rho_i, rho_o) 1 / max(1, rho_i / a, rho_o / a), a = max_albedo:
    f times it has directional albedo <= a everywhere (rho'(wi) <= rho(wi) / max(1, rho(wi) / a))
    and stays reciprocal (symmetric in wi, wo).  max_albedo None: 1 (no bound)."""
    if max_albedo is None:
        return np.ones(np.broadcast_shapes(np.shape(rho_i), np.shape(rho_o)))
    a = float(max_albedo)
    return 1.0 / np.maximum(np.maximum(1.0, np.asarray(rho_i) / a), np.asarray(rho_o) / a)


def baked_function(C, L, isotropic, cos_min=0.05, window=BAKE_WINDOW, max_albedo=1.0):
    """f(wi, wo) -> (...,) of a bake: :func:`evaluate_matrix` of the windowed C times the
    :func:`energy_bound` of its albedo (C full; isotropic: C is rotation invariant)."""
    Cw = windowed(C, L, window)

    def f(wi, wo):
        value = evaluate_matrix(Cw, L, wi, wo, cos_min)
        if max_albedo is None:
            return value
        rho_i = albedo_at(Cw, L, wi, cos_min, isotropic)
        rho_o = albedo_at(Cw, L, wo, cos_min, isotropic)
        return value * energy_bound(rho_i, rho_o, max_albedo)
    return f


def bake(result, n_theta=32, n_phi=64, cos_min=0.05, window=BAKE_WINDOW, max_albedo=1.0):
    """Tabulate f of a :class:`GonioResult` at bin centres.

    Isotropic: table (n_theta, n_theta, n_phi) over (theta_i, theta_o, phi_d), theta in
    [0, pi/2), phi_d = phi_o - phi_i in [0, pi] (the mirror symmetry of the reduced form).
    Anisotropic: (n_theta, n_phi, n_theta, n_phi) over (theta_i, phi_i, theta_o, phi_o),
    phi in [0, 2 pi).  f: :func:`baked_function` (``window``, ``max_albedo``).  Returns
    dict(table=..., theta=centres, phi=centres, axes=names)."""
    th = (np.arange(n_theta) + 0.5) * (0.5 * np.pi / n_theta)
    f = baked_function(result.full(), result.L, result.isotropic, cos_min, window, max_albedo)
    if result.isotropic:
        ph = (np.arange(n_phi) + 0.5) * (np.pi / n_phi)
        ti, to, pd = np.meshgrid(th, th, ph, indexing="ij")
        wi = direction(ti, np.zeros_like(ti))
        wo = direction(to, pd)
        axes: tuple[str, ...] = ("theta_i", "theta_o", "phi_d")
    else:
        ph = (np.arange(n_phi) + 0.5) * (2.0 * np.pi / n_phi)
        ti, pi_, to, po = np.meshgrid(th, ph, th, ph, indexing="ij")
        wi = direction(ti, pi_)
        wo = direction(to, po)
        axes = ("theta_i", "phi_i", "theta_o", "phi_o")
    return {"table": f(wi, wo), "theta": th, "phi": ph, "axes": axes, "cos_min": cos_min,
            "window": window, "max_albedo": max_albedo}


def azimuthal_average(result) -> np.ndarray:
    """Full SH matrix of a GonioResult, averaged over rotations about the normal (the
    isotropic part: matching |m| blocks only; an isotropic result is returned as it is)."""
    if result.isotropic:
        return result.full()
    return sh.iso_to_full(sh.full_to_iso(result.full(), result.L), result.L)


def gonio_table(result, shape=GONIO_TABLE_SHAPE, cos_min=0.05, window=BAKE_WINDOW,
                max_albedo=1.0):
    """Bake a simulated :class:`GonioResult` (grey) into a table:
    f = max(K_L, 0) / (max(cos_i, cos_min) max(cos_o, cos_min)) at the bin centres
    (:func:`evaluate_matrix`), K_L windowed by :func:`band_window`, energy bounded by
    :func:`energy_bound`.  An anisotropic result is baked as its :func:`azimuthal_average`
    (the isotropic table has no tangent frame)."""
    f = baked_function(azimuthal_average(result), result.L, True, cos_min, window, max_albedo)
    return table_from_function(f, shape, name=f"simulated {result.geometry}")


def anisotropic_table(result, n=ANISO_NODES, cos_min=0.05, window=BAKE_WINDOW,
                      max_albedo=1.0) -> AnisotropicBrdfTable:
    """Bake a simulated :class:`GonioResult` (grey; isotropic or not) into the renderers'
    anisotropic table (n nodes per disk axis): f = max(K_L, 0) / (max(cos_i, cos_min)
    max(cos_o, cos_min)) at the nodes (:func:`evaluate_matrix`), the local x axis being the
    tangent (brushed metal's grooves run along it), K_L windowed by :func:`band_window`,
    energy bounded by :func:`energy_bound`.  K on the grid is Y C Y^T with
    Y (n^2, (L+1)^2): one matrix product, not a per-pair sum."""
    w = node_directions(n).reshape(-1, 3)
    Y = sh.sh_eval(w, result.L)
    Cw = windowed(result.full(), result.L, window)
    K = np.maximum(Y @ Cw @ Y.T, 0.0)
    c = np.maximum(w[:, 2], cos_min)
    rho = albedo_at(Cw, result.L, w, cos_min) if max_albedo is not None else np.ones(len(w))
    f = K / (c[:, None] * c[None, :]) * energy_bound(rho[:, None], rho[None, :], max_albedo)
    return AnisotropicBrdfTable(f.reshape(n, n, n, n),
                                name=f"simulated {result.geometry} (anisotropic)")

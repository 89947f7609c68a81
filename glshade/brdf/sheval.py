"""Evaluating and baking a simulated SH BRDF matrix (:mod:`glshade.brdf.gonio`): the
band-limited kernel K_L, f = max(K_L, 0) / (cos cos) with the grazing clamp, tables at bin
centres, the azimuthal average and the renderers' table."""
from __future__ import annotations

import numpy as np

from glshade.brdf import sh
from glshade.brdf.tables import table_from_function
from glshade.model.brdf_aniso import AnisotropicBrdfTable, node_directions

GONIO_TABLE_SHAPE = (32, 32, 64)   # an L <= 16 SH BRDF varies slowly: 32 theta bins suffice
ANISO_NODES = 32                   # 32^4 RGB32F texels: 12 MiB; ~5-7 deg per node step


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


def bake(result, n_theta=32, n_phi=64, cos_min=0.05):
    """Tabulate f of a :class:`GonioResult` at bin centres.

    Isotropic: table (n_theta, n_theta, n_phi) over (theta_i, theta_o, phi_d), theta in
    [0, pi/2), phi_d = phi_o - phi_i in [0, pi] (the mirror symmetry of the reduced form).
    Anisotropic: (n_theta, n_phi, n_theta, n_phi) over (theta_i, phi_i, theta_o, phi_o),
    phi in [0, 2 pi).  Returns dict(table=..., theta=centres, phi=centres, axes=names)."""
    th = (np.arange(n_theta) + 0.5) * (0.5 * np.pi / n_theta)
    C = result.full()
    if result.isotropic:
        ph = (np.arange(n_phi) + 0.5) * (np.pi / n_phi)
        ti, to, pd = np.meshgrid(th, th, ph, indexing="ij")
        wi = direction(ti, np.zeros_like(ti))
        wo = direction(to, pd)
        axes = ("theta_i", "theta_o", "phi_d")
    else:
        ph = (np.arange(n_phi) + 0.5) * (2.0 * np.pi / n_phi)
        ti, pi_, to, po = np.meshgrid(th, ph, th, ph, indexing="ij")
        wi = direction(ti, pi_)
        wo = direction(to, po)
        axes = ("theta_i", "phi_i", "theta_o", "phi_o")
    table = evaluate_matrix(C, result.L, wi, wo, cos_min=cos_min)
    return {"table": table, "theta": th, "phi": ph, "axes": axes, "cos_min": cos_min}


def azimuthal_average(result) -> np.ndarray:
    """Full SH matrix of a GonioResult, averaged over rotations about the normal (the
    isotropic part: matching |m| blocks only; an isotropic result is returned as it is)."""
    if result.isotropic:
        return result.full()
    return sh.iso_to_full(sh.full_to_iso(result.full(), result.L), result.L)


def gonio_table(result, shape=GONIO_TABLE_SHAPE, cos_min=0.05):
    """Bake a simulated :class:`GonioResult` (grey) into a table:
    f = max(K_L, 0) / (max(cos_i, cos_min) max(cos_o, cos_min)) at the bin centres
    (:func:`evaluate_matrix`).  An anisotropic result is baked as its
    :func:`azimuthal_average` (the renderers have no tangent frame yet)."""
    C = azimuthal_average(result)
    return table_from_function(lambda wi, wo: evaluate_matrix(C, result.L, wi, wo, cos_min),
                               shape, name=f"simulated {result.geometry}")


def anisotropic_table(result, n=ANISO_NODES, cos_min=0.05) -> AnisotropicBrdfTable:
    """Bake a simulated :class:`GonioResult` (grey; isotropic or not) into the renderers'
    anisotropic table (n nodes per disk axis): f = max(K_L, 0) / (max(cos_i, cos_min)
    max(cos_o, cos_min)) at the nodes (:func:`evaluate_matrix`), the local x axis being the
    tangent (brushed metal's grooves run along it).  K on the grid is Y C Y^T with
    Y (n^2, (L+1)^2): one matrix product, not a per-pair sum."""
    w = node_directions(n).reshape(-1, 3)
    Y = sh.sh_eval(w, result.L)
    K = np.maximum(Y @ result.full() @ Y.T, 0.0)
    c = np.maximum(w[:, 2], cos_min)
    f = K / (c[:, None] * c[None, :])
    return AnisotropicBrdfTable(f.reshape(n, n, n, n),
                                name=f"simulated {result.geometry} (anisotropic)")

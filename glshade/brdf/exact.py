"""Exact references of the virtual gonioreflectometer (:mod:`glshade.brdf.gonio`): the
quadrature SH projection of a closed-form BRDF, the Lambertian plane's matrix and its
predicted Monte Carlo error, and a white-furnace tracer."""
from __future__ import annotations

import numpy as np

from glshade.brdf import sh


def project_isotropic(f, L, n_theta=64, n_phi=128):
    """Packed isotropic SH matrix of K = f cos cos for a BRDF callable f(wi, wo) (...,),
    by quadrature: Gauss-Legendre in z_i, z_o on [0, 1], midpoint in phi_d on [0, 2 pi):

        B_m[l, l'] = 2 pi int int int P_l^m(z_i) P_l'^m(z_o) K cos(m phi_d) dz_i dz_o dphi_d.
    """
    z, wz = sh.gauss_legendre(n_theta, 0.0, 1.0)
    ph = (np.arange(n_phi) + 0.5) * (2.0 * np.pi / n_phi)
    zi, zo, pd = np.meshgrid(z, z, ph, indexing="ij")
    si, so = np.sqrt(1 - zi * zi), np.sqrt(1 - zo * zo)
    wi = np.stack([si, np.zeros_like(si), zi], axis=-1)
    wo = np.stack([so * np.cos(pd), so * np.sin(pd), zo], axis=-1)
    K = f(wi, wo) * zi * zo
    P = sh.legendre_normalized(z, L)
    out = []
    dphi = 2.0 * np.pi / n_phi
    for m in range(L + 1):
        km = np.tensordot(K, np.cos(m * ph), axes=([2], [0])) * dphi      # (n_theta, n_theta)
        pw = P[m] * wz[:, None]                                             # (n_theta, L+1-m)
        out.append((2.0 * np.pi * pw.T @ km @ pw).ravel())
    return np.concatenate(out)


def lambert_matrix(rho, L):
    """Exact packed isotropic C of the Lambertian plane: only B_0 = (rho/pi) a a^T."""
    a = sh.hemisphere_cos_moments(L)
    packed = np.zeros(sh.iso_size(L))
    packed[: (L + 1) ** 2] = (rho / np.pi * np.outer(a, a)).ravel()
    return packed


def lambert_predicted_se(rho, L, rays, n=128):
    """Predicted standard error of the (symmetrised, isotropic) estimate for the Lambertian
    plane, packed like C.

    wi, wo are independent with pdf cos/pi; the rotation-averaged sample is
    X_ll' = pi rho P_l^m(z_i) P_l'^m(z_o) cos(m dphi), dphi uniform, and the symmetrised
    S = (X_ll' + X_l'l)/2 has E[S^2] = pi^2 rho^2 c_m (M_ll M_l'l' + M_ll'^2) / 2 with
    M_ll' = E[P_l^m P_l'^m] (z ~ 2 z dz), c_0 = 1, c_m = 1/2; se = sqrt((E[S^2] - B^2)/rays)."""
    z, wz = sh.gauss_legendre(n, 0.0, 1.0)
    P = sh.legendre_normalized(z, L)
    exact = lambert_matrix(rho, L)
    out = []
    for m in range(L + 1):
        M = (P[m] * (2.0 * wz * z)[:, None]).T @ P[m]
        d = np.diag(M)
        c2 = 1.0 if m == 0 else 0.5
        out.append((np.pi ** 2 * rho ** 2 * c2 * 0.5 * (np.outer(d, d) + M * M)).ravel())
    var = np.concatenate(out) - exact ** 2
    return np.sqrt(np.maximum(var, 0.0) / rays)


def white_furnace(geometry, rays_per_bin=20_000, bins=8, seed=0):
    """Directional albedo int f cos(theta_o) dwo by tracing: incidence with cos(theta_i)
    uniform in each of ``bins`` bins of [0, 1], phi uniform; the albedo is the mean
    throughput.  Returns (cos_centres (bins,), albedo (bins,), standard error (bins,))."""
    rng = np.random.default_rng([int(seed), 7919])
    edges = np.linspace(0.0, 1.0, bins + 1)
    alb, se = np.empty(bins), np.empty(bins)
    for b in range(bins):
        c = edges[b] + (edges[b + 1] - edges[b]) * rng.random(rays_per_bin)
        c = np.maximum(c, 1e-6)
        phi = 2.0 * np.pi * rng.random(rays_per_bin)
        s = np.sqrt(1.0 - c * c)
        wi = np.stack([s * np.cos(phi), s * np.sin(phi), c], axis=-1)
        _, w, _ = geometry.trace(wi, rng)
        alb[b] = w.mean()
        se[b] = w.std(ddof=1) / np.sqrt(rays_per_bin)
    return 0.5 * (edges[1:] + edges[:-1]), alb, se

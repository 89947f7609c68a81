"""A virtual gonioreflectometer (Westin, Arvo, Torrance 1992), float64 NumPy, vectorised.

A micro-geometry is a small class with
``trace(wi, rng) -> (wo, w, bounces)``: ``wi`` (N, 3) unit directions toward the light (the
rays travel along -wi and land at uniformly random points of the periodic footprint, which
the geometry samples itself), ``wo`` (N, 3) exit directions (unit, wo_z > 0 where w > 0),
``w`` (N,) throughput (0 for rays that are absorbed, discarded or still inside after
``max_bounces``), ``bounces`` (N,) int.  Vectorised over rays; Python loops only over the
bounce count.

Estimator (reconstruction, see research notes section 1.3): the symmetric kernel
K(wi, wo) = f(wi, wo) cos(theta_i) cos(theta_o) is projected on real orthonormal SH
(:mod:`sh`) up to band L on each side,

    C_jk = int int Y_j(wi) K(wi, wo) Y_k(wo) dwi dwo.

wi is drawn with pdf cos(theta_i)/pi; a ray exits at wo with throughput w; the sample value
pi w Y_j(wi) Y_k(wo) is unbiased for C_jk; finally C <- (C + C^T)/2 (exact reciprocity, still
unbiased).  Isotropic geometries use the reduced form of :mod:`sh` and, in addition, average
each sample analytically over a common rotation of wi and wo about the normal:
B_m[l, l'] ~ pi w P_l^m(z_i) P_l'^m(z_o) cos(m (phi_i - phi_o)) (less variance, same mean).
Rays are split into ``batches`` independent batches (each with its own generator
``default_rng([seed, b])``); the per-coefficient standard error is the batch standard
deviation / sqrt(batches).

The micro-geometries are in :mod:`glshade.brdf.micro` (Lambert plane, Beckmann
microsurface, V-grooves, brushed metal, velvet); evaluation and baking of the matrix in
:mod:`glshade.brdf.sheval`, the exact references in :mod:`glshade.brdf.exact` (all
re-exported here).
"""
from __future__ import annotations

import json
import time
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from glshade.brdf import sh
from glshade.brdf.exact import (
    lambert_matrix,
    lambert_predicted_se,
    project_isotropic,
    white_furnace,
)
from glshade.brdf.sampling import sample_cosine
from glshade.brdf.sheval import (
    ANISO_NODES,
    BAKE_WINDOW,
    GONIO_TABLE_SHAPE,
    SH_WINDOWS,
    albedo_at,
    anisotropic_table,
    azimuthal_average,
    bake,
    baked_function,
    band_window,
    direction,
    energy_bound,
    evaluate_matrix,
    gonio_table,
    kernel_from_matrix,
    windowed,
)
from glshade.frame import atomic_write
from glshade.model.reprs import compact_repr

FORMAT = "glshade-gonio-1"
__all__ = ["ANISO_NODES", "BAKE_WINDOW", "FORMAT", "GONIO_TABLE_SHAPE", "GonioResult",
           "SH_WINDOWS", "albedo_at", "anisotropic_table", "azimuthal_average", "bake",
           "baked_function", "band_window", "direction", "energy_bound", "evaluate_matrix",
           "gonio_table", "kernel_from_matrix", "windowed",
           "lambert_matrix", "lambert_predicted_se", "project_isotropic", "simulate",
           "white_furnace"]


# --------------------------------------------------------------------------- the SH matrix


@dataclass
class GonioResult:
    """A simulated BRDF as an SH matrix.

    C: full form ((L+1)^2, (L+1)^2), or the packed isotropic vector (:func:`sh.iso_size`,)
    (see :mod:`sh` for the layout); exactly symmetric (every block).  se: the per-coefficient
    standard error, same shape.  albedo / albedo_se: mean throughput over cos-weighted
    incidence (the hemispherical-hemispherical albedo) and its standard error; lost: rays
    still inside after max_bounces (counted with w = 0)."""

    __repr__ = compact_repr   # shapes, not values

    C: np.ndarray
    se: np.ndarray
    L: int
    isotropic: bool
    geometry: str
    params: dict
    rays: int
    seed: int
    batches: int
    chunk: int
    albedo: float = float("nan")
    albedo_se: float = float("nan")
    lost: int = 0
    mean_bounces: float = float("nan")
    seconds: float = float("nan")
    extra: dict = field(default_factory=dict)

    # ---- access
    def full(self):
        """The full ((L+1)^2, (L+1)^2) matrix (expanded from the packed form if isotropic)."""
        return sh.iso_to_full(self.C, self.L) if self.isotropic else np.asarray(self.C)

    def max_se(self):
        return float(np.max(self.se))

    def kernel(self, wi, wo):
        """Band-limited K_L(wi, wo) = sum_jk Y_j(wi) C_jk Y_k(wo), (...,) (not clamped)."""
        return kernel_from_matrix(self.full(), self.L, wi, wo)

    def evaluate(self, wi, wo, cos_min=0.05):
        """f(wi, wo) (...,) in 1/sr: see :func:`evaluate_matrix`."""
        return evaluate_matrix(self.full(), self.L, wi, wo, cos_min=cos_min)

    def bake(self, **kwargs):
        """Tabulate f: see :func:`bake`."""
        return bake(self, **kwargs)

    def to_brdf_table(self, window=BAKE_WINDOW):
        """f as the renderers' :class:`glshade.BrdfTable` (``Material(brdf=...)`` calls it),
        baked once per ``window`` (:func:`band_window`) and cached:
        :func:`glshade.brdf.sheval.gonio_table`."""
        band_window(0, window)                      # a bad name fails before the cache
        cache = self.__dict__.setdefault("_table", {})
        if window not in cache:
            cache[window] = gonio_table(self, window=window)
        return cache[window]

    def anisotropic_table(self, n=ANISO_NODES, window=BAKE_WINDOW):
        """f as an :class:`~glshade.model.brdf_aniso.AnisotropicBrdfTable` measured against
        the tangent (the geometry's x axis), n nodes per disk axis, baked once per (n,
        ``window``) and cached: ``Material(brdf=result.anisotropic_table())`` on a mesh with
        tangents renders the surface's anisotropy
        (:func:`glshade.brdf.sheval.anisotropic_table`)."""
        band_window(0, window)
        cache = self.__dict__.setdefault("_aniso", {})
        if (int(n), window) not in cache:
            cache[int(n), window] = anisotropic_table(self, int(n), window=window)
        return cache[int(n), window]

    def directional_albedo(self, cos_theta_i, cos_min=1e-3):
        """int K_L(wi, wo) dwo / cos(theta_i) for wi at cos_theta_i (phi = 0), (...,): uses
        int Y_k dw = sqrt(4 pi) delta_k0 (the whole sphere of wo; band-limited in wi)."""
        c = np.asarray(cos_theta_i, dtype=np.float64)
        wi = np.stack([np.sqrt(np.maximum(1 - c * c, 0)), np.zeros_like(c), c], axis=-1)
        yi = sh.sh_eval(wi, self.L)
        a = yi @ self.full()[:, 0] * np.sqrt(4.0 * np.pi)
        return a / np.maximum(c, cos_min)

    # ---- file
    def metadata(self):
        return {"format": FORMAT, "L": self.L, "isotropic": self.isotropic,
                "layout": "iso-blocks-m0..L-row-major" if self.isotropic else "full",
                "geometry": self.geometry, "params": self.params, "rays": self.rays,
                "seed": self.seed, "batches": self.batches, "chunk": self.chunk,
                "albedo": self.albedo, "albedo_se": self.albedo_se, "lost": self.lost,
                "mean_bounces": self.mean_bounces, "seconds": self.seconds,
                "max_se": self.max_se(), "kernel": "f cos(theta_i) cos(theta_o)",
                "sh": "real orthonormal, no Condon-Shortley phase, k = l(l+1)+m",
                "extra": self.extra}

    def save(self, path):
        """One .npz file, written atomically: arrays C, se, the JSON metadata (as uint8 bytes;
        no pickle) and ``table``, the bake the renderers use (:meth:`to_brdf_table`), so a
        scene file can name it (glshade.io.brdffile)."""
        meta = np.frombuffer(json.dumps(self.metadata()).encode("utf-8"), dtype=np.uint8)
        table = self.to_brdf_table().values
        atomic_write(Path(path), lambda fh: np.savez(fh, C=np.asarray(self.C),
                                                      se=np.asarray(self.se), meta=meta,
                                                      table=table))
        return path

    @classmethod
    def load(cls, path):
        """Read a file written by :meth:`save`; ValueError naming the file if it is not one."""
        try:
            with np.load(path, allow_pickle=False) as z:
                C, se = z["C"], z["se"]
                meta = json.loads(bytes(z["meta"]).decode("utf-8"))
        except (OSError, KeyError, ValueError, zipfile.BadZipFile, UnicodeDecodeError) as exc:
            raise ValueError(f"{path}: not a glshade gonioreflectometer file ({exc})") from None
        if meta.get("format") != FORMAT:
            raise ValueError(f"{path}: format {meta.get('format')!r}, expected {FORMAT!r}")
        L, iso = int(meta["L"]), bool(meta["isotropic"])
        shape = (sh.iso_size(L),) if iso else ((L + 1) ** 2, (L + 1) ** 2)
        if C.shape != shape or se.shape != shape:
            raise ValueError(f"{path}: C has shape {C.shape}, expected {shape} for L = {L}")
        return cls(C=C, se=se, L=L, isotropic=iso, geometry=meta["geometry"],
                   params=meta["params"], rays=int(meta["rays"]), seed=int(meta["seed"]),
                   batches=int(meta["batches"]), chunk=int(meta["chunk"]),
                   albedo=meta["albedo"], albedo_se=meta["albedo_se"], lost=int(meta["lost"]),
                   mean_bounces=meta["mean_bounces"], seconds=meta["seconds"],
                   extra=meta.get("extra", {}))


def _accumulate_full(acc, wi, wo, w, L):
    yi = sh.sh_eval(wi, L) * (np.pi * w)[:, None]
    yo = sh.sh_eval(wo, L)
    acc += yi.T @ yo


def _accumulate_iso(acc_blocks, wi, wo, w, L):
    """acc_blocks[m] += sum pi w p_l^m(z_i) p_l'^m(z_o) Re(u^m), u = (x_i + i y_i)(x_o - i y_o),
    with p the sin^m-reduced normalised Legendre functions (so the product is
    P_l^m P_l'^m cos(m dphi))."""
    pi_ = sh.pmm_reduced(wi[:, 2], L)
    po_ = sh.pmm_reduced(wo[:, 2], L)
    ur = wi[:, 0] * wo[:, 0] + wi[:, 1] * wo[:, 1]
    ui = wi[:, 1] * wo[:, 0] - wi[:, 0] * wo[:, 1]
    cr, ci = np.ones_like(ur), np.zeros_like(ur)
    base = np.pi * w
    for m in range(L + 1):
        if m > 0:
            cr, ci = cr * ur - ci * ui, cr * ui + ci * ur
        a = np.stack([pi_[l][m] for l in range(m, L + 1)], axis=-1) * (base * cr)[:, None]
        b = np.stack([po_[l][m] for l in range(m, L + 1)], axis=-1)
        acc_blocks[m] += a.T @ b


def _symmetrise(C, L, iso):
    if not iso:
        return 0.5 * (C + C.T)
    out = np.empty_like(C)
    off = sh.iso_offsets(L)
    for m in range(L + 1):
        n = L + 1 - m
        b = C[off[m]:off[m + 1]].reshape(n, n)
        out[off[m]:off[m + 1]] = (0.5 * (b + b.T)).ravel()
    return out


def simulate(geometry, L=8, rays=200_000, seed=0, isotropic=None, batches=32, chunk=65_536,
             progress=None, symmetrise=True):
    """Run the virtual gonioreflectometer: ``rays`` rays on ``geometry``, SH band limit L.

    isotropic: None = the geometry's own flag; True forces the reduced form (the azimuthal
    average of an anisotropic surface).  batches: independent batches for the standard error
    (>= 2).  chunk: rays traced per vectorised call (part of the reproducibility key: same
    seed, rays, batches, chunk -> identical C).  progress: None, True (tqdm bar) or a
    callable ``progress(done_rays, total_rays)``.  Returns a :class:`GonioResult`."""
    # 1. Validate the arguments; split the rays into batches of near-equal size.
    L = int(L)
    sh.n_coeffs(L)
    rays, batches, chunk = int(rays), int(batches), int(chunk)
    if batches < 2 or rays < batches:
        raise ValueError(f"need batches >= 2 and rays >= batches, got rays={rays}, "
                         f"batches={batches}")
    iso = bool(geometry.isotropic if isotropic is None else isotropic)
    sizes = np.full(batches, rays // batches)
    sizes[: rays % batches] += 1
    # 2. Progress reporting: a tqdm bar, the caller's callable, or none.
    bar = None
    if progress is True:
        from tqdm import tqdm
        bar = tqdm(total=rays, unit="ray", desc=geometry.name)
        report = lambda done, total: bar.update(done - bar.n)
    elif callable(progress):
        report = progress
    else:
        report = None
    # 3. Trace every batch with its own seeded generator, in chunks.
    t0 = time.perf_counter()
    est: list[np.ndarray] = []
    w_sum, w_sq, lost, bounce_sum, done = 0.0, 0.0, 0, 0, 0
    w_batch = []
    for b in range(batches):
        rng = np.random.default_rng([int(seed), b])
        acc: Any      # per-m blocks (isotropic) or one full matrix
        if iso:
            acc = [np.zeros((L + 1 - m, L + 1 - m)) for m in range(L + 1)]
        else:
            acc = np.zeros(((L + 1) ** 2, (L + 1) ** 2))
        wb = 0.0
        left = int(sizes[b])
        while left > 0:
            n = min(chunk, left)
            # 3a. Cosine-distributed incident directions, traced on the microsurface.
            wi = sample_cosine(n, rng)
            wo, w, nb = geometry.trace(wi, rng)
            w = np.asarray(w, dtype=np.float64)
            # 3b. Project the surviving rays' (wi, wo) pairs onto SH coefficients.
            live = w > 0.0
            if iso:
                _accumulate_iso(acc, wi[live], wo[live], w[live], L)
            else:
                _accumulate_full(acc, wi[live], wo[live], w[live], L)
            # 3c. Energy, lost-ray and bounce bookkeeping; report progress.
            wb += float(w.sum())
            w_sq += float(np.dot(w, w))
            lost += int(np.count_nonzero((w == 0.0) & (nb >= getattr(geometry, "max_bounces",
                                                                         np.inf))))
            bounce_sum += int(nb.sum())
            left -= n
            done += n
            if report is not None:
                report(done, rays)
        # 4. This batch's estimate: mean per ray, reciprocity-symmetrised on request.
        if iso:
            flat = np.concatenate([a.ravel() for a in acc])
        else:
            flat = acc
        est.append(_symmetrise(flat / sizes[b], L, iso) if symmetrise else flat / sizes[b])
        w_batch.append(wb / sizes[b])
        w_sum += wb
    if bar is not None:
        bar.close()
    # 5. Combine the batches: weighted mean and its standard error.
    estimates = np.array(est)
    wts = sizes / rays
    C = np.tensordot(wts, estimates, axes=1)
    se = np.std(estimates, axis=0, ddof=1) / np.sqrt(batches)
    # 6. The result, with everything needed to reproduce it.
    return GonioResult(
        C=C, se=se, L=L, isotropic=iso, geometry=geometry.name, params=geometry.params(),
        rays=rays, seed=int(seed), batches=batches, chunk=chunk, albedo=w_sum / rays,
        albedo_se=float(np.std(w_batch, ddof=1) / np.sqrt(batches)), lost=lost,
        mean_bounces=bounce_sum / rays, seconds=time.perf_counter() - t0,
        extra={} if symmetrise else {"symmetrised": False})

"""Error of a rendered frame against ground truth, in 8-bit levels (1/255 of full scale).

Regions: pixels covered by both frames split into *interior* (all 8 neighbours covered in
both, :func:`glshade.pixeldiff.interior_pixels`, the definition :func:`glshade.diff` uses) and the
*silhouette* band (the rest): tessellated outlines differ from the true outline, so errors
there are geometric and reported apart.  A pixel's error is its largest channel error.
"Float" metrics (suffix ``_f``) compare the clamped linear colours before quantisation;
8-bit metrics compare both images quantised as llvmpipe does (:func:`glshade.quantize`).
"""
from __future__ import annotations

from typing import Any

import numpy as np

from glshade.frame import quantize
from glshade.pixeldiff import interior_pixels


def regions(mask_a: np.ndarray, mask_b: np.ndarray):
    """(interior, silhouette) (H, W) bool masks of pixels covered by both."""
    both = mask_a & mask_b
    interior = interior_pixels(mask_a) & interior_pixels(mask_b) & both
    return interior, both & ~interior


def float_error(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(H, W) float64 levels: max over channels of 255 * |clamp(a) - clamp(b)|."""
    ca = np.clip(np.asarray(a, np.float64), 0.0, 1.0)
    cb = np.clip(np.asarray(b, np.float64), 0.0, 1.0)
    return 255.0 * np.abs(ca - cb).max(axis=2)


def level_error(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(H, W) int levels between the 8-bit quantised images."""
    return np.abs(quantize(a).astype(np.int32) - quantize(b).astype(np.int32)).max(axis=2)


def _summary(err: np.ndarray, suffix: str) -> dict:
    if err.size == 0:
        return {f"{k}{suffix}": None for k in ("rmse", "max", "p99", "mean")}
    return {f"rmse{suffix}": float(np.sqrt(np.mean(np.square(err, dtype=np.float64)))),
            f"max{suffix}": float(err.max()), f"p99{suffix}": float(np.percentile(err, 99)),
            f"mean{suffix}": float(err.mean())}


def compare(frame, truth, flip: bool = False) -> tuple[dict, np.ndarray]:
    """Metrics of ``frame`` against ``truth`` (Frames of one size) and the (H, W) float
    error map (levels; NaN where not covered by both).

    Keys: rmse/max/p99/mean (8-bit, interior), the same with ``_f`` (float, interior),
    sil_max_f / sil_rmse_f / sil_max (silhouette band), interior_px, silhouette_px,
    only_frame_px / only_truth_px (coverage differences), flip_mean (interior) and
    flip_frame (whole image) when ``flip`` is True.
    """
    interior, sil = regions(frame.mask, truth.mask)
    err_f = float_error(frame.color, truth.color)
    err_q = level_error(frame.color, truth.color)
    out: dict[str, Any] = {"interior_px": int(interior.sum()), "silhouette_px": int(sil.sum()),
           "only_frame_px": int((frame.mask & ~truth.mask).sum()),
           "only_truth_px": int((truth.mask & ~frame.mask).sum())}
    out.update(_summary(err_q[interior], ""))
    out.update(_summary(err_f[interior], "_f"))
    s = _summary(err_f[sil], "_f")
    out.update({"sil_max_f": s["max_f"], "sil_rmse_f": s["rmse_f"],
                "sil_max": int(err_q[sil].max()) if sil.any() else None})
    if flip:
        out.update(flip_metrics(frame, truth, interior))
    return out, np.where(interior | sil, err_f, np.nan)


def flip_available() -> str | None:
    """None if ``flip_evaluator`` imports, else the reason it does not."""
    try:
        import flip_evaluator  # noqa: F401  # importing is the check
    except Exception as exc:  # ImportError or a broken native extension
        return f"{type(exc).__name__}: {exc}"
    return None


def flip_metrics(frame, truth, interior: np.ndarray) -> dict:
    """NVIDIA FLIP (LDR) between the sRGB-encoded 8-bit images as a viewer sees them:
    flip_mean over the interior pixels and flip_frame over the whole frame (0 = identical)."""
    import flip_evaluator

    ref = truth.to_uint8(srgb=True).astype(np.float32) / 255.0
    test = frame.to_uint8(srgb=True).astype(np.float32) / 255.0
    emap, mean, _ = flip_evaluator.evaluate(ref, test, "LDR", inputsRGB=True, applyMagma=False)
    emap = np.asarray(emap, dtype=np.float64).reshape(interior.shape)
    return {"flip_mean": float(emap[interior].mean()) if interior.any() else None,
            "flip_frame": float(mean)}


def region_max(a: np.ndarray, b: np.ndarray, region: np.ndarray) -> float | None:
    """Largest float error (levels) between colours ``a`` and ``b`` (H, W, 3) over region."""
    if not region.any():
        return None
    return float(float_error(a, b)[region].max())

"""Figures reported beside the level counts on request (``--glshade-metrics rms,psnr,flip``):

* rms: root mean square of the 8-bit level differences over every channel of the pixels
  both images cover (levels);
* psnr: 20 log10(255 / rms) in dB (inf when identical);
* flip: NVIDIA FLIP (LDR, flip-evaluator) between the two images sRGB-encoded as a viewer sees
  them, mean over the whole frame (0 = identical).

They describe a comparison; they never decide it (the Tolerance does).
"""
from __future__ import annotations

import math

import numpy as np

METRICS = ("rms", "psnr", "flip")


def parse_metrics(text: str) -> tuple[str, ...]:
    """``"rms, psnr"`` -> ("rms", "psnr"); ValueError naming an unknown one, or flip without
    flip-evaluator installed."""
    names = tuple(t.strip().lower() for t in text.replace(",", " ").split() if t.strip())
    for name in names:
        if name not in METRICS:
            raise ValueError(f"glshade metrics: {name!r} is not one of {', '.join(METRICS)}")
    if "flip" in names:
        try:
            import flip_evaluator  # noqa: F401  # importing is the check
        except Exception as exc:    # ImportError or a broken native extension
            raise ValueError(f"glshade metrics: flip needs flip-evaluator (pip install "
                             f"flip-evaluator): {type(exc).__name__}: {exc}") from None
    return names


def metrics(a: np.ndarray, b: np.ndarray, both: np.ndarray, names) -> dict:
    """{name: value} of ``names`` between (H, W, 3) uint8 linear levels ``a`` and ``b`` over
    the (H, W) bool pixels ``both`` cover (FLIP: the whole frame)."""
    out: dict = {}
    if not names:
        return out
    d = a[both].astype(np.float64) - b[both].astype(np.float64)
    rms = float(np.sqrt(np.mean(d * d))) if d.size else 0.0
    if "rms" in names:
        out["rms"] = rms
    if "psnr" in names:
        out["psnr"] = math.inf if rms == 0 else 20.0 * math.log10(255.0 / rms)
    if "flip" in names:
        out["flip"] = flip(a, b)
    return out


def flip(a: np.ndarray, b: np.ndarray) -> float:
    """Mean FLIP (LDR) of linear 8-bit ``a`` against ``b``, both sRGB-encoded first."""
    import flip_evaluator

    from glshade.frame import quantize

    srgb_of_linear = quantize(np.arange(256) / 255.0, srgb=True)   # the 256 levels' encodings
    test = srgb_of_linear[a].astype(np.float32) / 255.0
    ref = srgb_of_linear[b].astype(np.float32) / 255.0
    _, mean, _ = flip_evaluator.evaluate(ref, test, "LDR", inputsRGB=True, applyMagma=False)
    return float(mean)


def metrics_text(values: dict) -> str:
    """``"rms 0.41 levels, psnr 55.8 dB, flip 0.0012"``."""
    units = {"rms": " levels", "psnr": " dB", "flip": ""}
    return ", ".join(f"{k} {v:.4g}{units[k]}" for k, v in values.items())

"""Pixel diffs between frames: the numbers a failing image test needs to explain itself.

Error is measured in 8-bit levels (1/255 of full scale) after clamping and quantising both
images as llvmpipe does; a pixel's error is its largest channel error.  Pixels covered by both
images split into *interior* (all 8 neighbours covered in both) and the *silhouette* band.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from glshade.frame import Frame, atomic_write, quantize


@dataclass(frozen=True)
class Stats:
    """Per-pixel error statistics over one region (levels)."""

    pixels: int
    max: int
    mean: float
    p99: float
    at_0: int
    at_1: int
    at_2_or_more: int

    @classmethod
    def of(cls, err: np.ndarray) -> "Stats":
        if err.size == 0:
            return cls(0, 0, 0.0, 0.0, 0, 0, 0)
        return cls(int(err.size), int(err.max()), float(err.mean()),
                   float(np.percentile(err, 99)), int((err == 0).sum()), int((err == 1).sum()),
                   int((err >= 2).sum()))

    def __str__(self) -> str:
        return (f"{self.pixels} px: max {self.max}, mean {self.mean:.4f}, p99 {self.p99:.2f}; "
                f"at 0: {self.at_0}, at 1: {self.at_1}, at >=2: {self.at_2_or_more}")


@dataclass
class DiffReport:
    """Result of :func:`diff` (``a`` is the image under test, ``b`` the reference)."""

    size: tuple[int, int]
    interior: Stats
    silhouette: Stats
    coverage_mismatches: int
    only_in_a: int
    only_in_b: int
    worst: dict
    float_max_interior: float | None
    ambiguous: int               # snap-ambiguous pixels (excluded from the counts above)
    ambiguous_mismatches: int    # coverage disagreements among them
    ambiguous_max: int           # largest error among them where both images cover
    error: np.ndarray            # (H, W) int levels, 0 where not covered by both
    mask_a: np.ndarray           # (H, W) bool coverage of a
    mask_b: np.ndarray           # (H, W) bool coverage of b

    @property
    def mismatch(self) -> np.ndarray:
        """(H, W) bool: pixels covered by exactly one of the images."""
        return self.mask_a != self.mask_b

    @property
    def fraction_interior_at_1(self) -> float:
        return self.interior.at_1 / max(self.interior.pixels, 1)

    def failures(self, max_level: int = 1, max_fraction_at_1: float = 0.0005,
                 silhouette_max_level: int = 1, max_coverage_mismatches: int = 0,
                 float_tolerance: float | None = None) -> list[str]:
        """Reasons this diff breaks the given tolerances (empty when it passes)."""
        out = []
        if self.interior.max > max_level:
            out.append(f"interior max {self.interior.max} > {max_level} levels")
        if self.fraction_interior_at_1 > max_fraction_at_1:
            out.append(f"{100 * self.fraction_interior_at_1:.4f} % of interior pixels at "
                       f"1 level > {100 * max_fraction_at_1:.4f} %")
        if self.silhouette.max > silhouette_max_level:
            out.append(f"silhouette max {self.silhouette.max} > {silhouette_max_level} levels")
        if self.coverage_mismatches > max_coverage_mismatches:
            out.append(f"{self.coverage_mismatches} coverage mismatches > "
                       f"{max_coverage_mismatches}")
        if float_tolerance is not None and self.float_max_interior is not None \
                and self.float_max_interior > float_tolerance:
            out.append(f"interior float error {self.float_max_interior:.3g} > "
                       f"{float_tolerance:.3g}")
        return out

    def heatmap(self, path) -> Path:
        """Write a PNG: error levels black -> red -> yellow -> white (scaled to the max),
        pixels covered only by ``a`` in cyan, only by ``b`` in magenta (see :func:`heat_rgb`)."""
        from PIL import Image

        pixels = heat_rgb(self.error, int(self.error.max()), self.mask_a & ~self.mask_b,
                          self.mask_b & ~self.mask_a)
        return atomic_write(Path(path), lambda f: Image.fromarray(pixels, "RGB").save(f, "PNG"))

    def __str__(self) -> str:
        lines = [f"diff of {self.size[0]}x{self.size[1]} images",
                 f"  interior:   {self.interior}",
                 f"  silhouette: {self.silhouette}",
                 f"  coverage mismatches: {self.coverage_mismatches} "
                 f"(only in a: {self.only_in_a}, only in b: {self.only_in_b})",
                 f"  worst pixel: {self.worst or None}",
                 f"  ambiguous pixels (within 1/256 px of an edge, or of a jump of the model; excluded): "
                 f"{self.ambiguous}, of which coverage mismatches {self.ambiguous_mismatches}, "
                 f"max error {self.ambiguous_max}"]
        if self.float_max_interior is not None:
            lines.append(f"  interior float max |a - b|: {self.float_max_interior:.3g}")
        return "\n".join(lines)


def heat_rgb(error: np.ndarray, top: int, only_a=None, only_b=None) -> np.ndarray:
    """(H, W, 3) uint8 heat-map of ``error`` (H, W) levels: black -> red -> yellow -> white
    over 0..``top``; pixels covered only by image a in cyan, only by b in magenta."""
    t = np.asarray(error, dtype=np.float64) / max(int(top), 1)
    rgb = np.stack([np.clip(3 * t, 0, 1), np.clip(3 * t - 1, 0, 1), np.clip(3 * t - 2, 0, 1)],
                   axis=-1)
    if only_a is not None:
        rgb[only_a] = (0.0, 1.0, 1.0)
    if only_b is not None:
        rgb[only_b] = (1.0, 0.0, 1.0)
    return quantize(rgb)


def _ambiguous(x, shape) -> np.ndarray:
    amb = getattr(x, "ambiguous", None)
    return np.zeros(shape, bool) if amb is None else np.asarray(amb, bool)


def _as_image(x, mask):
    """(levels uint8 (H, W, 3), float color or None, mask (H, W) bool)."""
    if isinstance(x, Frame):
        return x.to_uint8(), x.color, x.mask if mask is None else mask
    arr = np.asarray(x)
    if arr.ndim != 3 or arr.shape[2] < 3:
        raise ValueError(f"expected a Frame or an (H, W, 3) array, got shape {arr.shape}")
    arr = arr[..., :3]
    m = np.ones(arr.shape[:2], bool) if mask is None else np.asarray(mask, bool)
    if arr.dtype == np.uint8:
        return arr, None, m
    return quantize(arr), arr.astype(np.float64), m


def interior_pixels(mask: np.ndarray) -> np.ndarray:
    """Pixels whose 8 neighbours are all covered (outside the image counts as covered)."""
    p = np.pad(mask, 1, constant_values=True)
    h, w = mask.shape
    out = mask.copy()
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            out &= p[1 + dr:1 + dr + h, 1 + dc:1 + dc + w]
    return out


def diff(a, b, *, mask_a=None, mask_b=None) -> DiffReport:
    """Compare image ``a`` (under test) with ``b`` (reference): Frames or (H, W, 3) arrays
    (float linear, or uint8 levels).  Masks default to the Frames' coverage (arrays: all)."""
    qa, fa, ma = _as_image(a, mask_a)
    qb, fb, mb = _as_image(b, mask_b)
    if qa.shape != qb.shape:
        raise ValueError(f"image sizes differ: {qa.shape[1]}x{qa.shape[0]} vs "
                         f"{qb.shape[1]}x{qb.shape[0]}")
    amb = _ambiguous(a, ma.shape) | _ambiguous(b, mb.shape)
    err = np.abs(qa.astype(np.int32) - qb.astype(np.int32)).max(axis=2)
    err = np.where(ma & mb, err, 0)
    both = ma & mb & ~amb
    interior = interior_pixels(ma) & interior_pixels(mb) & both
    silhouette = both & ~interior
    worst = {}
    if both.any():
        idx = np.flatnonzero(both)
        r, c = np.unravel_index(int(idx[np.argmax(err.ravel()[idx])]), err.shape)
        worst = {"row": int(r), "col": int(c), "levels": int(err[r, c]),
                 "a": qa[r, c].tolist(), "b": qb[r, c].tolist()}
    float_max = None
    if fa is not None and fb is not None and interior.any():
        float_max = float(np.abs(fa - fb)[interior].max())
    mismatch = (ma != mb) & ~amb
    return DiffReport(size=(qa.shape[1], qa.shape[0]), interior=Stats.of(err[interior]),
                      silhouette=Stats.of(err[silhouette]),
                      coverage_mismatches=int(mismatch.sum()),
                      only_in_a=int((ma & ~mb & ~amb).sum()),
                      only_in_b=int((mb & ~ma & ~amb).sum()),
                      ambiguous=int(amb.sum()), ambiguous_mismatches=int(((ma != mb) & amb).sum()),
                      ambiguous_max=int(err[amb].max()) if amb.any() else 0,
                      worst=worst, float_max_interior=float_max, error=err, mask_a=ma,
                      mask_b=mb)


def assert_close(a, b, *, max_level: int = 1, max_fraction_at_1: float = 0.0005,
                 silhouette_max_level: int = 1, max_coverage_mismatches: int = 0,
                 float_tolerance: float | None = None, heatmap=None) -> DiffReport:
    """Raise AssertionError (message: the full report and what failed) unless ``a`` matches
    ``b`` within the DESIGN section 6 targets by default; optionally write a heat-map PNG."""
    report = diff(a, b)
    problems = report.failures(max_level, max_fraction_at_1, silhouette_max_level,
                               max_coverage_mismatches, float_tolerance)
    if heatmap is not None and problems:
        report.heatmap(heatmap)
    if problems:
        raise AssertionError("images differ: " + "; ".join(problems) + "\n" + str(report))
    return report

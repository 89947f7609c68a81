"""Pixel diffs between frames: the numbers a failing image test needs to explain itself.

Error is measured in 8-bit levels (1/255 of full scale) after clamping and quantising both
images as llvmpipe does; a pixel's error is its largest channel error.  Pixels covered by both
images split into *interior* (every pixel within ``silhouette_width`` covered in both) and the
*silhouette* band.  One :class:`~glshade.tolerance.Tolerance` decides the verdict.

Coverage: a Frame's mask; an image's alpha channel (RGBA PNG or (H, W, 4) array, alpha above
half scale = covered); or a mask passed in.  An image without any (plain RGB) is judged on the
other image's coverage, and only when neither has one does every pixel count as covered.  The
report's ``coverage`` says which rule each side used.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from glshade.frame import Frame, atomic_write, pil_png, quantize
from glshade.io.images import read_image
from glshade.model.errors import GlshadeError
from glshade.tolerance import Tolerance, ToleranceError


class SizeMismatchError(GlshadeError, ValueError):
    """The two images of a diff differ in size (:func:`assert_close` fails instead)."""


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

    @property
    def above_0(self) -> int:
        """Pixels with an error of at least 1 level."""
        return self.pixels - self.at_0

    def __str__(self) -> str:
        return (f"{self.pixels} px: max {self.max}, mean {self.mean:.4f}, p99 {self.p99:.2f}; "
                f"at 0: {self.at_0}, at 1: {self.at_1}, at >=2: {self.at_2_or_more}")


@dataclass(repr=False)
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
    tolerance: Tolerance = Tolerance()   # the rule of :attr:`passed` and :meth:`failures`
    coverage: str = ""           # which coverage rule each image's mask came from
    # float |a - b| (largest channel) of the interior pixels exactly 1 level apart, when both
    # images carry float colour: those within the float tolerance are rounding ties
    float_at_1: np.ndarray | None = None

    @property
    def mismatch(self) -> np.ndarray:
        """(H, W) bool: pixels covered by exactly one of the images."""
        return self.mask_a != self.mask_b

    @property
    def fraction_interior_at_1(self) -> float:
        return self.interior.at_1 / max(self.interior.pixels, 1)

    @property
    def fraction_interior_above_0(self) -> float:
        return self.interior.above_0 / max(self.interior.pixels, 1)

    def rounding_ties(self, max_float_error: float | None = None) -> int:
        """Interior pixels 1 level apart whose float colours differ by at most
        ``max_float_error`` (default: the tolerance's): a quantisation boundary lies between
        two values that agree to float precision, so either level is right.  0 unless both
        images are float and a float tolerance is set."""
        limit = self.tolerance.max_float_error if max_float_error is None else max_float_error
        if limit is None or self.float_at_1 is None:
            return 0
        return int(np.count_nonzero(self.float_at_1 <= limit))

    def failures(self, tolerance: Tolerance | None = None, **fields) -> list[str]:
        """Reasons this diff breaks ``tolerance`` (default: the report's own), with any
        :class:`Tolerance` fields given as keywords replaced; empty when it passes."""
        tol = Tolerance.of(self.tolerance if tolerance is None else tolerance, **fields)
        if tol.silhouette_width != self.tolerance.silhouette_width:
            raise ToleranceError("silhouette_width", f"this report split the pixels with a "
                                 f"{self.tolerance.silhouette_width} px band; pass "
                                 f"silhouette_width={tol.silhouette_width} to glshade.diff")
        out = []
        if self.interior.max > tol.max_levels:
            out.append(f"interior max {self.interior.max} > {tol.max_levels} levels")
        ties = self.rounding_ties(tol.max_float_error)
        fraction = (self.interior.above_0 - ties) / max(self.interior.pixels, 1)
        if fraction > tol.max_fraction_above_0:
            tied = f" (not counting {ties} rounding ties)" if ties else ""
            out.append(f"{100 * fraction:.4f} % of interior pixels above 0 levels{tied} > "
                       f"{100 * tol.max_fraction_above_0:.4f} %")
        if self.silhouette.max > tol.silhouette_max_levels:
            out.append(f"silhouette max {self.silhouette.max} > {tol.silhouette_max_levels} "
                       "levels")
        if self.coverage_mismatches > tol.max_coverage_mismatches:
            out.append(f"{self.coverage_mismatches} coverage mismatches > "
                       f"{tol.max_coverage_mismatches}")
        if tol.max_float_error is not None and self.float_max_interior is not None \
                and self.float_max_interior > tol.max_float_error:
            out.append(f"interior float error {self.float_max_interior:.3g} > "
                       f"{tol.max_float_error:.3g}")
        return out

    @property
    def passed(self) -> bool:
        """True when the images match within :attr:`tolerance`."""
        return not self.failures()

    def verdict(self) -> str:
        """One line: ``PASS (tolerance)`` or ``FAIL: reasons``."""
        problems = self.failures()
        if problems:
            return "FAIL: " + "; ".join(problems)
        return f"PASS ({self.tolerance})"

    def heatmap(self, path) -> Path:
        """Write a PNG: error levels black -> red -> yellow -> white (scaled to the max),
        pixels covered only by ``a`` in cyan, only by ``b`` in magenta (see :func:`heat_rgb`)."""
        from PIL import Image

        pixels = heat_rgb(self.error, int(self.error.max()), self.mask_a & ~self.mask_b,
                          self.mask_b & ~self.mask_a)
        return atomic_write(Path(path), lambda f: Image.fromarray(pixels, "RGB").save(
            f, **pil_png(srgb=True)))            # heat colours are display (sRGB) colours

    def __repr__(self) -> str:
        verdict = "; ".join(self.failures()) or "within the DESIGN targets"
        return (f"DiffReport({self.size[0]}x{self.size[1]}: interior max {self.interior.max} "
                f"({self.interior.at_1:,} px at 1, {self.interior.at_2_or_more:,} at >=2 of "
                f"{self.interior.pixels:,}), silhouette max {self.silhouette.max}, coverage "
                f"mismatches {self.coverage_mismatches}\n           {verdict})")

    def __str__(self) -> str:
        lines = [f"diff of {self.size[0]}x{self.size[1]} images",
                 f"  coverage: {self.coverage}",
                 f"  interior:   {self.interior}",
                 f"  silhouette: {self.silhouette}",
                 f"  coverage mismatches: {self.coverage_mismatches} "
                 f"(only in a: {self.only_in_a}, only in b: {self.only_in_b})",
                 f"  worst pixel: {self.worst or None}",
                 "  ambiguous pixels (within 1/256 px of an edge, of a jump of the model, "
                 f"or a depth tie; excluded): "
                 f"{self.ambiguous}, of which coverage mismatches {self.ambiguous_mismatches}, "
                 f"max error {self.ambiguous_max}"]
        if self.float_max_interior is not None:
            lines.append(f"  interior float max |a - b|: {self.float_max_interior:.3g}")
        if self.rounding_ties():
            lines.append(f"  rounding ties (1 level apart, float |a - b| <= "
                         f"{self.tolerance.max_float_error:.3g}): {self.rounding_ties()}")
        lines.append(f"  verdict: {self.verdict()}")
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
    """(levels uint8 (H, W, 3), float colour or None, mask (H, W) bool or None, rule)."""
    if isinstance(x, Frame):
        color = None if x.color.dtype == np.uint8 else x.color  # an 8-bit frame: levels only
        if mask is not None:
            return x.to_uint8(x.srgb), color, np.asarray(mask, bool), "the mask given"
        return x.to_uint8(x.srgb), color, x.mask, "its Frame's coverage"
    arr = read_image(x) if isinstance(x, (str, Path)) else np.asarray(x)
    if arr.ndim != 3 or arr.shape[2] not in (3, 4):
        raise ValueError(f"expected a Frame, an (H, W, 3) or (H, W, 4) array or an image "
                         f"file, got shape {arr.shape}")
    full = {np.dtype(np.uint8): 255, np.dtype(np.uint16): 65535}.get(arr.dtype, 1.0)
    if mask is not None:
        m, rule = np.asarray(mask, bool), "the mask given"
    elif arr.shape[2] == 4:
        m, rule = arr[..., 3] > full / 2, "its alpha channel"
    else:
        m, rule = None, None
    rgb = arr[..., :3]
    if arr.dtype == np.uint8:
        return rgb, None, m, rule
    colour = rgb.astype(np.float64) / full
    return quantize(colour), colour, m, rule


def _masks(ma, ra, mb, rb, shape):
    """Both masks and the report's coverage text, lending one image's mask to the other."""
    if ma is None and mb is None:
        full = np.ones(shape, bool)
        return full, full, "neither image carries coverage (plain RGB): every pixel counts"
    if ma is None:
        return mb, mb, f"b: {rb}; a: b's (a is plain RGB)"
    if mb is None:
        return ma, ma, f"a: {ra}; b: a's (b is plain RGB)"
    return ma, mb, f"a: {ra}; b: {rb}"


def interior_pixels(mask: np.ndarray, width: int = 1) -> np.ndarray:
    """Pixels with every pixel within ``width`` (in x and y) covered; outside the image
    counts as covered.  ``width`` 0: the mask itself."""
    out = np.asarray(mask, bool).copy()
    h, w = out.shape
    for _ in range(width):   # width 3x3 erosions = one (2 width + 1)^2 erosion
        p = np.pad(out, 1, constant_values=True)
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                out &= p[1 + dr:1 + dr + h, 1 + dc:1 + dc + w]
    return out


def diff(a, b, *, mask_a=None, mask_b=None, tolerance: Tolerance | None = None,
         **fields) -> DiffReport:
    """Compare image ``a`` (under test) with ``b`` (reference): Frames, (H, W, 3 | 4) arrays
    (float linear, uint8 or uint16 levels; a 4th channel is coverage) or ``.png`` / ``.npy``
    files.  ``tolerance`` (with any of its fields as keywords) is what the report's
    :attr:`~DiffReport.passed` and :meth:`~DiffReport.verdict` judge by; its
    ``silhouette_width`` sets the band.  Coverage: see the module docstring."""
    tol = Tolerance.of(tolerance, **fields)
    qa, fa, ma, ra = _as_image(a, mask_a)
    qb, fb, mb, rb = _as_image(b, mask_b)
    if qa.shape != qb.shape:
        raise SizeMismatchError(f"image sizes differ: a is {qa.shape[1]}x{qa.shape[0]}, "
                                f"b is {qb.shape[1]}x{qb.shape[0]} pixels")
    ma, mb, coverage = _masks(ma, ra, mb, rb, qa.shape[:2])
    amb = _ambiguous(a, ma.shape) | _ambiguous(b, mb.shape)
    err = np.abs(qa.astype(np.int32) - qb.astype(np.int32)).max(axis=2)
    err = np.where(ma & mb, err, 0)
    both = ma & mb & ~amb
    interior = interior_pixels(ma, tol.silhouette_width) & \
        interior_pixels(mb, tol.silhouette_width) & both
    silhouette = both & ~interior
    float_max = float_at_1 = None
    if fa is not None and fb is not None and interior.any():
        float_err = np.abs(fa - fb).max(axis=2)
        float_max = float(float_err[interior].max())
        float_at_1 = float_err[interior & (err == 1)]
    mismatch = (ma != mb) & ~amb
    return DiffReport(size=(qa.shape[1], qa.shape[0]), interior=Stats.of(err[interior]),
                      silhouette=Stats.of(err[silhouette]),
                      coverage_mismatches=int(mismatch.sum()),
                      only_in_a=int((ma & ~mb & ~amb).sum()),
                      only_in_b=int((mb & ~ma & ~amb).sum()),
                      ambiguous=int(amb.sum()), ambiguous_mismatches=int(((ma != mb) & amb).sum()),
                      ambiguous_max=int(err[amb].max()) if amb.any() else 0,
                      worst=_worst(err, both, qa, qb), float_max_interior=float_max, error=err,
                      mask_a=ma, mask_b=mb, tolerance=tol, coverage=coverage,
                      float_at_1=float_at_1)


def _worst(err, both, qa, qb) -> dict:
    if not both.any():
        return {}
    idx = np.flatnonzero(both)
    r, c = np.unravel_index(int(idx[np.argmax(err.ravel()[idx])]), err.shape)
    return {"row": int(r), "col": int(c), "levels": int(err[r, c]), "a": qa[r, c].tolist(),
            "b": qb[r, c].tolist()}


def assert_close(a, b, *, tolerance: Tolerance | None = None, heatmap=None, mask_a=None,
                 mask_b=None, **fields) -> DiffReport:
    """Raise AssertionError (message: what failed, then the full report) unless ``a``
    matches ``b`` within ``tolerance`` (default: glshade's accuracy targets, see
    :class:`Tolerance`; its fields may be given as keywords).  Inputs as for :func:`diff`;
    images of different sizes fail too.  ``heatmap``: a PNG path written on failure."""
    __tracebackhide__ = True  # pytest shows the caller's line, not this one
    tol = Tolerance.of(tolerance, **fields)
    try:
        report = diff(a, b, mask_a=mask_a, mask_b=mask_b, tolerance=tol)
    except SizeMismatchError as exc:
        raise AssertionError(f"{exc} (re-render at the baseline's size, or update the "
                             "baseline)") from None
    problems = report.failures()
    if problems:
        if heatmap is not None:
            report.heatmap(heatmap)
        raise AssertionError("images differ: " + "; ".join(problems) + "\n" + str(report))
    return report

"""Pixel diffs between frames: the numbers a failing image test needs to explain itself.

Error is measured in 8-bit levels (1/255 of full scale) after clamping and quantising both
images as llvmpipe does; a pixel's error is its largest channel error.  The levels are linear
or sRGB (see docs/colour.md): an 8-bit frame or a PNG whose colour chunks say so fixes them
(two sides that say different things are refused), a float frame is quantised in whichever the
other side holds, ``srgb=`` asks; two float sides are compared in sRGB levels, as they display
(and as ``glshade compare`` measures), except GL against the NumPy reference (a Frame of
``backend="reference"``), judged in linear levels as its accuracy targets are; stored levels
that say nothing (an untagged PNG, an 8-bit array) are linear.  The report's ``levels`` says
which, and how each side's encoding was known (an untagged PNG is *assumed* to match).

Pixels covered by both images are ``covered``; they split into *interior* (every pixel within
``silhouette_width`` covered in both) and the *silhouette* band.  One
:class:`~glshade.tolerance.Tolerance` decides the verdict.

Coverage: a Frame's mask; an image's alpha channel (RGBA PNG or (H, W, 4) array, alpha above
half scale = covered); the ``glCV`` chunk of a plain RGB PNG glshade saved (its Frame's mask,
:func:`glshade.png.coverage_chunk`); or a mask passed in.  An image without any (plain RGB) is
judged on the other image's coverage, and its pixels outside that coverage are compared too,
with the other image's background there (the report's ``background``).  When both carry
coverage and neither has alpha (Frames, plain RGB PNGs) their backgrounds are seen, so the
pixels neither covers are compared too (``background`` again): a change anywhere fails.  An
alpha channel or a mask given hides the background.  Only when neither has coverage does every
pixel count as covered.  The report's ``coverage`` says which rule each side used.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from glshade.frame import Frame, quantize
from glshade.io.heatmap import heat_rgb, heatmap_png
from glshade.io.images import png_coverage, png_encoding, read_image
from glshade.model.errors import GlshadeError
from glshade.tolerance import Tolerance, ToleranceError


class SizeMismatchError(GlshadeError, ValueError):
    """The two images of a diff differ in size (:func:`assert_close` fails instead)."""


class EncodingMismatchError(GlshadeError, ValueError):
    """The two images of a diff hold levels of different encodings (sRGB and linear)."""


__all__ = ["DiffReport", "EncodingMismatchError", "SizeMismatchError", "Stats", "assert_close",
           "diff", "heat_rgb", "interior_pixels"]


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
    def of(cls, err: np.ndarray) -> Stats:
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
    """Result of :func:`diff` (``a`` is the image under test, ``b`` the reference).

    All errors are in 8-bit levels (of :attr:`levels`), a pixel's error being its largest
    channel error; snap-ambiguous pixels are left out of every count but the ``ambiguous`` ones.

    Attributes
    ----------
    size : (int, int)
        (width, height) in pixels.
    interior, silhouette : Stats
        Error statistics over the interior pixels and over the silhouette band (both covered).
    coverage_mismatches : int
        Pixels covered by exactly one image.
    only_in_a, only_in_b : int
        Pixels covered by ``a`` only, by ``b`` only.
    worst : dict
        The worst covered pixel: ``row``, ``col``, ``levels`` and the levels of ``a`` and
        ``b`` there; empty when no pixel is covered by both.
    float_max_interior : float or None
        Largest interior float ``|a - b|`` (linear units) when both images carry float colour.
    ambiguous : int
        Snap-ambiguous pixels (excluded from the counts above).
    ambiguous_mismatches : int
        Coverage disagreements among them.
    ambiguous_max : int
        Largest error among them where both images cover.
    error : (H, W) numpy.ndarray of int
        Error in levels, 0 where not covered by both (nor compared as background).
    mask_a, mask_b : (H, W) numpy.ndarray of bool
        Coverage of ``a`` and of ``b``.
    tolerance : Tolerance
        The rule of :attr:`passed` and :meth:`failures`.
    coverage : str
        Which coverage rule each image's mask came from.
    levels : {"linear", "sRGB"}
        The encoding of the 8-bit levels compared.
    encoding : str
        How each side's encoding was known (or assumed).
    background : Stats
        Pixels outside the lent coverage, compared with the other image's background; or,
        when both images carry coverage and neither has alpha (Frames, plain RGB PNGs with
        glshade's coverage chunk), the pixels neither covers (see the module docstring);
        empty when an alpha channel or a mask given hides the background.
    background_of : {"a", "b", "both", ""}
        Whose background: the side with coverage; "both": where neither covers.
    float_at_1 : numpy.ndarray of float or None
        Float ``|a - b|`` (largest channel) of the interior pixels exactly 1 level apart, when
        both images carry float colour: those within the float tolerance are rounding ties.
    ambiguous_at : (H, W) numpy.ndarray of bool or None
        The ambiguous pixels, if any.
    mismatch : (H, W) numpy.ndarray of bool
        Pixels covered by exactly one of the images (a property).
    covered : Stats
        Statistics over every pixel both images cover (a property; see :attr:`covered`).
    fraction_interior_at_1, fraction_interior_above_0 : float
        Fractions (0..1) of interior pixels exactly 1 level off, and at least 1 level off.
    passed : bool
        True when the images match within :attr:`tolerance` (a property).
    """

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
    levels: str = "linear"       # the encoding of the 8-bit levels compared: linear or sRGB
    encoding: str = ""           # how each side's encoding was known (or assumed)
    # pixels outside the lent coverage, compared with the other image's background (see the
    # module docstring); empty when both images carry coverage
    background: Stats = Stats(0, 0, 0.0, 0.0, 0, 0, 0)
    background_of: str = ""      # whose background: "a", "b" (the side with coverage), "both"
    # float |a - b| (largest channel) of the interior pixels exactly 1 level apart, when both
    # images carry float colour: those within the float tolerance are rounding ties
    float_at_1: np.ndarray | None = None
    ambiguous_at: np.ndarray | None = None   # (H, W) bool: the ambiguous pixels, if any

    @property
    def mismatch(self) -> np.ndarray:
        """(H, W) bool: pixels covered by exactly one of the images."""
        return self.mask_a != self.mask_b

    @property
    def covered(self) -> Stats:
        """Statistics over every pixel both images cover (interior and silhouette, not the
        ambiguous ones): the one figure glshade prints for a comparison."""
        both = self.mask_a & self.mask_b & ~self._ambiguous_mask()
        return Stats.of(self.error[both])

    def _ambiguous_mask(self) -> np.ndarray:
        return self.ambiguous_at if self.ambiguous_at is not None else \
            np.zeros(self.error.shape, bool)

    def figure(self) -> str:
        """One line: the largest error and how many pixels differ by more than 1 level, in
        which levels and over which pixels (what compare, view and diff all print)."""
        s = self.covered
        over = (f"all {s.pixels:,} px (neither image carries coverage)"
                if self.coverage.startswith("neither") else
                f"the {s.pixels:,} px both images cover")
        return (f"max {s.max} {self.levels} levels over {over}; "
                f"{s.at_2_or_more:,} px ({100 * s.at_2_or_more / max(s.pixels, 1):.2f} %) "
                f"differ by > 1 level")

    @property
    def fraction_interior_at_1(self) -> float:
        """Fraction (0..1) of interior pixels exactly 1 level off."""
        return self.interior.at_1 / max(self.interior.pixels, 1)

    @property
    def fraction_interior_above_0(self) -> float:
        """Fraction (0..1) of interior pixels at least 1 level off."""
        return self.interior.above_0 / max(self.interior.pixels, 1)

    def rounding_ties(self, max_float_error: float | None = None) -> int:
        """Interior pixels 1 level apart whose float colours differ by at most ``max_float_error``.

        A quantisation boundary lies between two values that agree to float precision, so either
        level is right.

        Parameters
        ----------
        max_float_error : float or None
            Linear units; None: the tolerance's.

        Returns
        -------
        int
            The count; 0 unless both images are float and a float tolerance is set.
        """
        limit = self.tolerance.max_float_error if max_float_error is None else max_float_error
        if limit is None or self.float_at_1 is None:
            return 0
        return int(np.count_nonzero(self.float_at_1 <= limit))

    def failures(self, tolerance: Tolerance | None = None, **fields) -> list[str]:
        """Reasons this diff breaks ``tolerance``; empty when it passes.

        Parameters
        ----------
        tolerance : Tolerance or None
            None: the report's own.
        **fields
            :class:`Tolerance` fields replacing those of ``tolerance``.

        Returns
        -------
        list of str
            One line per broken limit.

        Raises
        ------
        ToleranceError
            An unknown field, or a ``silhouette_width`` other than the one the report split the
            pixels with (pass it to :func:`diff` instead).
        """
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
        if self.background.max > tol.max_levels and self.background_of == "both":
            out.append(f"background max {self.background.max} > {tol.max_levels} levels "
                       f"({self.background.above_0:,} px that neither image covers differ)")
        elif self.background.max > tol.max_levels:
            other = "b" if self.background_of == "a" else "a"
            out.append(f"background max {self.background.max} > {tol.max_levels} levels "
                       f"({self.background.above_0:,} px of {other}, which has no coverage "
                       f"of its own, differ from {self.background_of}'s background outside "
                       f"{self.background_of}'s coverage)")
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
        """Write a PNG of the error.

        Error levels black -> red -> yellow -> white (scaled to the max), pixels covered only by
        ``a`` in cyan, only by ``b`` in magenta (see :func:`heat_rgb`), with a colour bar of its
        scale in :attr:`levels` levels beside the map (the map's pixels are columns 0..W-1, rows
        0..H-1 of the picture).

        Parameters
        ----------
        path : str or Path
            The ``.png`` file.

        Returns
        -------
        Path
            The file written.
        """
        return heatmap_png(path, self.error, self.mask_a & ~self.mask_b,
                           self.mask_b & ~self.mask_a, f"{self.levels} levels")

    def __repr__(self) -> str:
        verdict = "; ".join(self.failures()) or "within the accuracy targets"
        return (f"DiffReport({self.size[0]}x{self.size[1]}: interior max {self.interior.max} "
                f"{self.levels} levels "
                f"({self.interior.at_1:,} px at 1, {self.interior.at_2_or_more:,} at >=2 of "
                f"{self.interior.pixels:,}), silhouette max {self.silhouette.max}, coverage "
                f"mismatches {self.coverage_mismatches}\n           {verdict})")

    def __str__(self) -> str:
        lines = [f"diff of {self.size[0]}x{self.size[1]} images, errors in 8-bit {self.levels} "
                 "levels (largest channel)",
                 f"  levels: {self.levels} ({self.encoding})" if self.encoding else
                 f"  levels: {self.levels}",
                 f"  coverage: {self.coverage}",
                 f"  both cover: {self.figure()}",
                 f"  interior:   {self.interior}",
                 f"  silhouette: {self.silhouette}"]
        if self.background.pixels and self.background_of == "both":
            lines.append(f"  background (neither covers): {self.background}")
        elif self.background.pixels:
            lines.append(f"  background (outside {self.background_of}'s coverage, against "
                         f"its background): {self.background}")
        lines += [
                 f"  coverage mismatches: {self.coverage_mismatches} "
                 f"(only in a: {self.only_in_a}, only in b: {self.only_in_b})",
                 f"  worst pixel: {_worst_text(self.worst)}",
                 "  ambiguous pixels (within rounding of a jump of the model, or a depth tie "
                 "without exact depth; excluded): "
                 f"{self.ambiguous}, of which coverage mismatches {self.ambiguous_mismatches}, "
                 f"max error {self.ambiguous_max}"]
        if self.float_max_interior is not None:
            lines.append(f"  interior float max |a - b|: {self.float_max_interior:.3g}")
        if self.rounding_ties():
            lines.append(f"  rounding ties (1 level apart, float |a - b| <= "
                         f"{self.tolerance.max_float_error:.3g}): {self.rounding_ties()}")
        lines.append(f"  verdict: {self.verdict()}")
        return "\n".join(lines)


def _ambiguous(x, shape) -> np.ndarray:
    amb = getattr(x, "ambiguous", None)
    return np.zeros(shape, bool) if amb is None else np.asarray(amb, bool)


@dataclass
class _Side:
    """One image of a diff as read: ``levels`` (H, W, 3) uint8 where they are stored (8-bit
    frames and files), ``colour`` (H, W, 3) float where there is float colour, the coverage
    mask and its rule, the encoding it declares (None: float, either; or unknown) and what
    it is, for the report."""

    levels: np.ndarray | None
    colour: np.ndarray | None
    mask: np.ndarray | None
    rule: str | None
    encoding: str | None
    source: str
    linear_float: bool = True    # colour holds linear values (16-bit sRGB files do not)
    frame: bool = False          # a Frame (not a file or an array)
    reference: bool = False      # a Frame of the NumPy reference backend
    shows_ground: bool = True    # its uncovered pixels are visible (no alpha, no mask given)

    def quantised(self, encoding: str) -> np.ndarray:
        if self.levels is not None:
            return self.levels
        assert self.colour is not None      # a float side
        return quantize(self.colour, srgb=encoding == "sRGB")

    def describe(self, encoding: str) -> str:
        if self.encoding is not None:
            return self.source
        if self.levels is None:
            return f"{self.source}, quantised to {encoding} levels"
        return f"{self.source}, assumed {encoding}"


def _frame_side(x: Frame, mask) -> _Side:
    m, rule = ((np.asarray(mask, bool), "the mask given") if mask is not None
               else (x.mask, "its Frame's coverage"))
    if x.color.dtype == np.uint8:     # an 8-bit frame: its levels only
        enc = "sRGB" if x.srgb else "linear"
        return _Side(x.to_uint8(x.srgb), None, m, rule, enc, f"an 8-bit {enc} frame",
                     frame=True, shows_ground=mask is None)
    return _Side(None, x.color, m, rule, None, "a float frame", frame=True,
                 reference=x.backend == "reference", shows_ground=mask is None)


def _as_image(x, mask) -> _Side:
    if isinstance(x, Frame):
        return _frame_side(x, mask)
    arr = read_image(x) if isinstance(x, (str, Path)) else np.asarray(x)
    if arr.ndim != 3 or arr.shape[2] not in (3, 4):
        raise ValueError(f"expected a Frame, an (H, W, 3) or (H, W, 4) array or an image "
                         f"file, got shape {arr.shape}")
    full = {np.dtype(np.uint8): 255, np.dtype(np.uint16): 65535}.get(arr.dtype, 1.0)
    m: np.ndarray | None = None
    rule: str | None = None
    if mask is not None:
        m, rule = np.asarray(mask, bool), "the mask given"
    elif arr.shape[2] == 4:
        m, rule = arr[..., 3] > full / 2, "its alpha channel"
    elif isinstance(x, (str, Path)) and (chunk := png_coverage(x)) is not None:
        m, rule = chunk, "its coverage chunk (glCV, as glshade saved it)"
    rgb = arr[..., :3]
    enc, source = _file_encoding(x, arr)
    shows = mask is None and arr.shape[2] == 3
    if arr.dtype.kind == "f":
        return _Side(None, rgb, m, rule, None, source, shows_ground=shows)
    if arr.dtype == np.uint8:
        return _Side(rgb, None, m, rule, enc, source, shows_ground=shows)
    colour = rgb.astype(np.float64) / full      # 16-bit: float colour in its own encoding
    return _Side(quantize(colour), colour, m, rule, enc, source, linear_float=enc != "sRGB",
                 shows_ground=shows)


def _file_encoding(x, arr) -> tuple[str | None, str]:
    """(declared encoding or None, what the image is) of a file or an array."""
    bits = {np.dtype(np.uint8): "8-bit", np.dtype(np.uint16): "16-bit"}.get(arr.dtype)
    if not isinstance(x, (str, Path)):
        return None, (f"a {bits} array" if bits else "a float array (linear)")
    if bits is None:
        return None, f"{Path(x).name} (float, linear)"
    enc = png_encoding(x)
    if enc is None:
        return None, f"{Path(x).name} (untagged {bits} PNG)"
    chunk = "its sRGB chunk" if enc == "sRGB" else "its gAMA 1.0 chunk"
    return enc, f"{Path(x).name} ({bits} {enc}, {chunk})"


def _levels(sa: _Side, sb: _Side, srgb: bool | None) -> tuple[str, str]:
    """The encoding both sides are compared in, and the report's line on how it was chosen;
    EncodingMismatchError where the sides (or ``srgb``) contradict each other."""
    declared = [(n, s) for n, s in (("a", sa), ("b", sb)) if s.encoding is not None]
    if len({s.encoding for _, s in declared}) > 1:
        raise EncodingMismatchError(
            f"a holds {sa.encoding} levels ({sa.source}) and b {sb.encoding} levels "
            f"({sb.source}): not comparable; save both with srgb=False (linear, the exact "
            "values) or both with srgb=True")
    asked = None if srgb is None else ("sRGB" if srgb else "linear")
    if asked is not None and declared and declared[0][1].encoding != asked:
        n, s = declared[0]
        raise EncodingMismatchError(f"srgb={srgb}: {n} holds {s.encoding} levels "
                                    f"({s.source}), which cannot be re-encoded; pass "
                                    f"srgb={not srgb} or leave srgb out")
    floats = sa.levels is None and sb.levels is None
    oracle = floats and (sa.reference or sb.reference)
    if asked:
        chosen, why = asked, f"srgb={srgb}"
    elif declared:
        chosen, why = declared[0][1].encoding or "linear", ""
    elif oracle:
        chosen, why = "linear", "GL against the NumPy reference: its accuracy targets' levels"
    elif floats:
        chosen, why = "sRGB", "two float images: compared as they display"
    else:
        chosen, why = "linear", ""
    # files and arrays only: a Frame's float and 8-bit paths give the same report
    said = [f"{n}: {s.describe(chosen)}" for n, s in (("a", sa), ("b", sb)) if not s.frame]
    return chosen, "; ".join(said + [why] if why else said) or "frames"


def _masks(sa: _Side, sb: _Side, shape):
    """Both masks, the background to compare (H, W) bool and whose it is, and the report's
    coverage text, lending one image's mask to the other."""
    none = np.zeros(shape, bool)
    ma, mb, ra, rb = sa.mask, sb.mask, sa.rule, sb.rule
    if ma is None and mb is None:
        full = np.ones(shape, bool)
        return full, full, none, "", "neither image carries coverage (plain RGB): every " \
                                     "pixel counts"
    if ma is None:
        assert mb is not None
        return mb, mb, ~mb, "b", f"b: {rb}; a: b's, and b's background elsewhere (a is " \
                                 "plain RGB)"
    if mb is None:
        assert ma is not None
        return ma, ma, ~ma, "a", f"a: {ra}; b: a's, and a's background elsewhere (b is " \
                                 "plain RGB)"
    if sa.shows_ground and sb.shows_ground:    # no alpha: the background is seen, so compared
        return ma, mb, ~ma & ~mb, "both", f"a: {ra}; b: {rb}; where neither covers, their " \
                                          "backgrounds (both shown: no alpha)"
    return ma, mb, none, "", f"a: {ra}; b: {rb}"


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
         srgb: bool | None = None, **fields) -> DiffReport:
    """Compare image ``a`` (under test) with ``b`` (reference).

    Parameters
    ----------
    a, b : Frame, numpy.ndarray, str or Path
        Frames, (H, W, 3 | 4) arrays (float linear, uint8 or uint16 levels; a 4th channel is
        coverage) or ``.png`` / ``.npy`` files.
    mask_a, mask_b : (H, W) array_like of bool or None
        Coverage passed in (see the module docstring for the coverage rules).
    tolerance : Tolerance or None
        What the report's :attr:`~DiffReport.passed` and :meth:`~DiffReport.verdict` judge by;
        its ``silhouette_width`` sets the band.  None: glshade's accuracy targets.
    srgb : bool or None
        Compare sRGB (True) or linear (False) levels; None: as the images say; two float
        images in sRGB (as ``glshade compare``), GL against the reference in linear, untagged
        levels linear (see the module docstring).
    **fields
        :class:`Tolerance` fields replacing those of ``tolerance``.

    Returns
    -------
    DiffReport

    Raises
    ------
    SizeMismatchError
        The images differ in size.
    EncodingMismatchError
        The two sides say they hold levels of different encodings.
    ToleranceError
        An unknown tolerance field.
    """
    tol = Tolerance.of(tolerance, **fields)
    sa, sb = _as_image(a, mask_a), _as_image(b, mask_b)
    levels, encoding = _levels(sa, sb, srgb)
    qa, qb = sa.quantised(levels), sb.quantised(levels)
    if qa.shape != qb.shape:
        raise SizeMismatchError(f"image sizes differ: a is {qa.shape[1]}x{qa.shape[0]}, "
                                f"b is {qb.shape[1]}x{qb.shape[0]} pixels")
    ma, mb, ground, ground_of, coverage = _masks(sa, sb, qa.shape[:2])
    amb = _ambiguous(a, ma.shape) | _ambiguous(b, mb.shape)
    err = np.abs(qa.astype(np.int32) - qb.astype(np.int32)).max(axis=2)
    ground &= ~amb
    err = np.where((ma & mb) | ground, err, 0)
    both = ma & mb & ~amb
    interior = interior_pixels(ma, tol.silhouette_width) & \
        interior_pixels(mb, tol.silhouette_width) & both
    silhouette = both & ~interior
    float_max = float_at_1 = None
    fa = sa.colour if sa.linear_float and levels == "linear" or sa.levels is None else None
    fb = sb.colour if sb.linear_float and levels == "linear" or sb.levels is None else None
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
                      float_at_1=float_at_1, ambiguous_at=amb if amb.any() else None,
                      levels=levels, encoding=encoding, background=Stats.of(err[ground]),
                      background_of=ground_of)


def _worst(err, both, qa, qb) -> dict:
    if not both.any():
        return {}
    idx = np.flatnonzero(both)
    r, c = np.unravel_index(int(idx[np.argmax(err.ravel()[idx])]), err.shape)
    return {"row": int(r), "col": int(c), "levels": int(err[r, c]), "a": qa[r, c].tolist(),
            "b": qb[r, c].tolist()}


def assert_close(a, b, *, tolerance: Tolerance | None = None, heatmap=None, mask_a=None,
                 mask_b=None, srgb: bool | None = None, **fields) -> DiffReport:
    """Raise AssertionError unless ``a`` matches ``b`` within ``tolerance``.

    Parameters
    ----------
    a, b : Frame, numpy.ndarray, str or Path
        As for :func:`diff`.
    tolerance : Tolerance or None
        Default: glshade's accuracy targets, see :class:`Tolerance`.
    heatmap : str, Path or None
        A PNG path written on failure (:meth:`DiffReport.heatmap`).
    mask_a, mask_b : (H, W) array_like of bool or None
        As for :func:`diff`.
    srgb : bool or None
        As for :func:`diff`.
    **fields
        :class:`Tolerance` fields replacing those of ``tolerance``.

    Returns
    -------
    DiffReport
        The report of a match.

    Raises
    ------
    AssertionError
        The images differ beyond the tolerance (message: what failed, then the full report);
        images of different sizes fail too.
    """
    __tracebackhide__ = True  # pytest shows the caller's line, not this one
    tol = Tolerance.of(tolerance, **fields)
    try:
        report = diff(a, b, mask_a=mask_a, mask_b=mask_b, tolerance=tol, srgb=srgb)
    except SizeMismatchError as exc:
        raise AssertionError(f"{exc} (re-render at the baseline's size, or update the "
                             "baseline)") from None
    problems = report.failures()
    if problems:
        if heatmap is not None:
            report.heatmap(heatmap)
        raise AssertionError("images differ: " + "; ".join(problems) + "\n" + str(report))
    return report


def _worst_text(worst: dict | None) -> str:
    """``worst`` (row, col, levels, a, b) as one line: ``row 12, col 34: 3 levels (a [100,
    103, 100], b [100, 100, 100])``; ``none`` for identical images."""
    if not worst or not worst["levels"]:
        return "none (no pixel differs)"
    return (f"row {worst['row']}, col {worst['col']}: {worst['levels']} levels "
            f"(a {list(worst['a'])}, b {list(worst['b'])})")

"""``glshade diff A B``: compare two images (8- or 16-bit PNG, RGB or RGBA) or frames
(``.npy``) with :func:`glshade.diff`, print the report and exit 0 / 1 by the
:class:`~glshade.Tolerance` its options give (one option per field; the defaults are the
library's, so ``glshade diff`` and ``glshade.assert_close`` agree).  An alpha channel is the
image's coverage, as in the library (and so is the ``glCV`` chunk of a plain RGB PNG glshade
saved); the levels compared are the ones the PNGs' colour chunks name (an untagged PNG is
assumed to match the other, and the report says so); two float ``.npy`` frames: sRGB levels,
as they display, ``--linear`` for linear.  Exit 0 within
tolerance, 1 over it or when the sizes differ, 2 for bad input."""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from glshade.io.images import ImageFileError, png_encoding, read_array, read_image
from glshade.io.outputs import UsageError, check_output
from glshade.pixeldiff import diff
from glshade.tolerance import Tolerance, ToleranceError

# Tolerance field -> (option, metavar, type, help)
OPTIONS = {
    "max_levels": ("--max-levels", "LEVELS", int,
                   "largest interior error in 8-bit levels (default 1)"),
    "max_fraction_above_0": ("--max-fraction-above-0", "F", float,
                             "fraction of interior pixels allowed above 0 levels "
                             "(default 0.0005, i.e. 0.05 %%)"),
    "max_coverage_mismatches": ("--max-coverage-mismatches", "N", int,
                                "pixels covered in one image only (default 0)"),
    "silhouette_width": ("--silhouette-width", "PX", int,
                         "width of the band along coverage edges judged apart (default 1)"),
    "silhouette_max_levels": ("--silhouette-max-levels", "LEVELS", int,
                              "largest error in that band (default 1)"),
    "max_float_error": ("--max-float-error", "E", float,
                        "largest interior float |A - B| where both are float .npy "
                        "(default: not checked)"),
}


def add_options(d) -> None:
    """The tolerance options of ``glshade diff`` (defaults: :class:`Tolerance`'s)."""
    for field, (option, metavar, kind, text) in OPTIONS.items():
        d.add_argument(option, dest=field, type=kind, metavar=metavar, help=text)
    d.add_argument("--tolerance", dest="old_tolerance", help=argparse.SUPPRESS)
    enc = d.add_mutually_exclusive_group()
    enc.add_argument("--linear", dest="srgb", action="store_const", const=False,
                     help="compare float .npy frames in linear levels (default: sRGB, as "
                          "they display and as glshade compare measures; PNGs: the levels "
                          "their colour chunks name)")
    enc.add_argument("--srgb", dest="srgb", action="store_const", const=True,
                     help="compare in sRGB levels (float .npy frames are by default)")


def tolerance(args) -> Tolerance:
    """The Tolerance of the parsed options; an out-of-range value names its option."""
    if args.old_tolerance is not None:
        raise UsageError("--tolerance: replaced by the Tolerance options: --max-levels and "
                         "--silhouette-max-levels (and --max-fraction-above-0)")
    given = {f: getattr(args, f) for f in OPTIONS if getattr(args, f) is not None}
    try:
        return Tolerance(**given)
    except ToleranceError as exc:
        raise UsageError(str(exc).replace(f"{exc.field}:", f"{OPTIONS[exc.field][0]}:", 1)) \
            from None


def image(path, option: str) -> np.ndarray:
    """(H, W, 3 | 4) array of an image file; errors name the option."""
    try:
        return read_image(path)
    except ImageFileError as exc:
        raise UsageError(f"{option}: {exc}") from None


def read_mask(path, shape: tuple[int, int]) -> np.ndarray:
    """(H, W) bool: nonzero pixels of a PNG (as grey) or of a 2-D .npy array."""
    path = Path(path)
    try:
        arr = read_array(path, grey=True)
    except ImageFileError as exc:
        raise UsageError(f"--mask: {exc}") from None
    if arr.shape != shape:
        raise UsageError(f"--mask: {path}: shape {arr.shape} does not match the images "
                         f"{shape}")
    return arr != 0


def same_encoding(a, b) -> None:
    """UsageError if A and B are PNGs that say they are encoded differently."""
    ea, eb = png_encoding(a), png_encoding(b)
    if ea and eb and ea != eb:
        raise UsageError(f"A is {ea}-encoded and B {eb} (their PNG colour chunks say so): "
                         "their levels are not comparable; render both with --linear (the "
                         "exact values) or both with --srgb")


def split_masks(args) -> None:
    """Give A and B back their files when ``--mask`` (one or more values) came first and
    took them: the last values of ``--mask`` fill the missing A, B, in order."""
    masks = list(args.mask or [])
    missing = [name for name in ("a", "b") if getattr(args, name) is None]
    take = min(len(missing), len(masks))
    if take:
        taken, masks = masks[len(masks) - take:], masks[:len(masks) - take]
        for name, value in zip(missing[len(missing) - take:], taken, strict=False):
            setattr(args, name, value)
        args.mask = masks
    if args.a is None or args.b is None or args.mask == []:
        raise UsageError("diff: needs two images A and B (and, with --mask, one or two mask "
                         "files): glshade diff A B [--mask MASK [MASK_B]]")


def run(args) -> int:
    """The ``diff`` command (see ``glshade diff --help``)."""
    split_masks(args)
    tol = tolerance(args)
    same_encoding(args.a, args.b)
    a, b = image(args.a, "A"), image(args.b, "B")
    masks = [read_mask(m, a.shape[:2]) for m in args.mask or []]
    if len(masks) > 2:
        raise UsageError("--mask: give one mask (for both images) or two (A's, then B's)")
    mask_a, mask_b = (masks * 2)[:2] if masks else (None, None)
    heat = None
    if args.heatmap:
        heat = check_output(args.heatmap, [args.a, args.b] + list(args.mask or []), (".png",),
                            "--heatmap")
    if a.shape[:2] != b.shape[:2]:     # a failed comparison, not bad input
        print(f"FAIL: image sizes differ: A ({args.a}) is {a.shape[1]}x{a.shape[0]}, B "
              f"({args.b}) is {b.shape[1]}x{b.shape[0]} pixels")
        return 1
    report = diff(Path(args.a), Path(args.b), mask_a=mask_a, mask_b=mask_b, tolerance=tol,
                  srgb=getattr(args, "srgb", None))
    if heat is not None:
        print(f"heat-map -> {report.heatmap(heat)}")
    print(report)       # its last line is the verdict
    return 0 if report.passed else 1

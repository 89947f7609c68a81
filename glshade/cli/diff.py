"""``glshade diff A B``: compare two images (8-bit PNG) or frames (``.npy``, float linear or
uint8) with :func:`glshade.diff`, print the report and exit 0 / 1 by tolerance."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from glshade.diff import diff
from glshade.io.outputs import UsageError, check_output

_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def read_image(path, option: str) -> np.ndarray:
    """(H, W, 3) uint8 levels (PNG, or uint8 .npy) or float64 linear colour (float .npy)."""
    path = Path(path)
    arr = _read_array(path, option, "RGB")
    if arr.ndim != 3 or arr.shape[2] not in (3, 4):
        raise UsageError(f"{option}: {path}: expected an (H, W, 3) or (H, W, 4) image, got "
                         f"shape {arr.shape}")
    if arr.dtype == np.uint8:
        return arr[..., :3]
    if arr.dtype.kind != "f":
        raise UsageError(f"{option}: {path}: expected float or uint8 values, got {arr.dtype}")
    return arr[..., :3].astype(np.float64)


def read_mask(path, shape: tuple[int, int]) -> np.ndarray:
    """(H, W) bool: nonzero pixels of a PNG (as grey) or of a 2-D .npy array."""
    path = Path(path)
    arr = _read_array(path, "--mask", "L")
    if arr.shape != shape:
        raise UsageError(f"--mask: {path}: shape {arr.shape} does not match the images "
                         f"{shape}")
    return arr != 0


def _read_array(path: Path, option: str, mode: str) -> np.ndarray:
    if not path.is_file():
        raise UsageError(f"{option}: {path}: no such file")
    suffix = path.suffix.lower()
    if suffix == ".npy":
        try:
            return np.load(path, allow_pickle=False)  # never unpickle: no code from files
        except ValueError as exc:
            raise UsageError(f"{option}: {path}: not a plain .npy array ({exc})") from None
    if suffix != ".png":
        raise UsageError(f"{option}: {path}: unsupported extension {suffix or '(none)'!r}; "
                         "use .png or .npy")
    with open(path, "rb") as f:
        head = f.read(33)
    if head[:8] != _PNG_SIGNATURE:
        raise UsageError(f"{option}: {path}: not a PNG file")
    if head[24] == 16:
        raise UsageError(f"{option}: {path}: 16-bit PNG; compare 8-bit PNGs or .npy frames "
                         "(glshade render -o NAME.npy)")
    from PIL import Image

    with Image.open(path) as im:
        return np.asarray(im.convert(mode))


def run(args) -> int:
    """The ``diff`` command (see ``glshade diff --help``)."""
    if args.tolerance < 0:
        raise UsageError(f"--tolerance: expected levels >= 0, got {args.tolerance}")
    a, b = read_image(args.a, "A"), read_image(args.b, "B")
    if a.shape != b.shape:
        raise UsageError(f"A and B differ in size: {a.shape[1]}x{a.shape[0]} vs "
                         f"{b.shape[1]}x{b.shape[0]}")
    masks = [read_mask(m, a.shape[:2]) for m in args.mask or []]
    if len(masks) > 2:
        raise UsageError("--mask: give one mask (for both images) or two (A's, then B's)")
    mask_a, mask_b = (masks * 2)[:2] if masks else (None, None)
    heat = None
    if args.heatmap:
        heat = check_output(args.heatmap, [args.a, args.b] + list(args.mask or []), (".png",),
                            "--heatmap")
    report = diff(a, b, mask_a=mask_a, mask_b=mask_b)
    problems = report.failures(max_level=args.tolerance, max_fraction_at_1=1.0,
                               silhouette_max_level=args.tolerance, max_coverage_mismatches=0)
    print(report)
    if heat is not None:
        print(f"heat-map -> {report.heatmap(heat)}")
    worst = max(report.interior.max, report.silhouette.max)
    if problems:
        print(f"FAIL (tolerance {args.tolerance} levels): {'; '.join(problems)}")
        return 1
    print(f"PASS: max {worst} levels <= tolerance {args.tolerance}, "
          f"{report.coverage_mismatches} coverage mismatches")
    return 0

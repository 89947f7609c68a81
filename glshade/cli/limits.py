"""The resource-limit options shared by ``render``, ``compare`` and ``batch``:
``--max-pixels`` and ``--max-triangles`` (see :mod:`glshade.model.limits`)."""
from __future__ import annotations

import argparse

from glshade.model.limits import DEFAULT_MAX_PIXELS, DEFAULT_MAX_TRIANGLES, Limits


def _count(text: str) -> int:
    """A whole number >= 0; ``8192x8192`` is read as the product (pixels)."""
    try:
        parts = [int(p.replace("_", "").replace(",", "")) for p in text.lower().split("x")]
    except ValueError:
        parts = []
    if len(parts) not in (1, 2) or any(p < 0 for p in parts):
        raise argparse.ArgumentTypeError(f"expected a whole number >= 0 (0: no limit) or "
                                         f"WxH, got {text!r}")
    return parts[0] * (parts[1] if len(parts) == 2 else 1)


def add_limit_options(p: argparse.ArgumentParser) -> None:
    """--max-pixels and --max-triangles on parser ``p``."""
    p.add_argument("--max-pixels", type=_count, default=DEFAULT_MAX_PIXELS, metavar="N|WxH",
                   help=f"pixel budget per image (default {DEFAULT_MAX_PIXELS:,} = 8192x8192; "
                        "0: no limit)")
    p.add_argument("--max-triangles", type=_count, default=DEFAULT_MAX_TRIANGLES, metavar="N",
                   help=f"triangle budget per scene (default {DEFAULT_MAX_TRIANGLES:,}; "
                        "0: no limit)")


def limits_from(args) -> Limits:
    """The :class:`Limits` the options of ``args`` ask for."""
    return Limits(max_pixels=args.max_pixels, max_triangles=args.max_triangles)

"""Heat-map pictures of per-pixel errors: the colours, and a PNG that carries its own scale.

Error levels run black -> red -> yellow -> white over 0..top; pixels covered only by image a
are cyan, only by b magenta.  :func:`heatmap_png` writes the map with a colour bar beside it,
ticks at 0, top / 2 and top, and the unit (which levels) under it, so the picture explains
itself without the report.  Heat colours are display colours: the PNG is tagged sRGB.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from glshade.frame import atomic_write, pil_png, quantize

BAR_W = 12          # colour bar width, px
GAP = 4             # between the map and its bar, px
LABELS_W = 64       # room for the tick labels and the unit right of the bar, px
FONT_SIZE = 11
INK = (20, 20, 20)
PAPER = (255, 255, 255)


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


def with_colour_bar(heat: np.ndarray, top: int, unit: str) -> np.ndarray:
    """(H + a text line, W + bar, 3) uint8: ``heat`` (H, W, 3) on paper with a colour bar of
    0..``top`` to its right with tick labels, and under it the line "|a - b| in ``unit``"
    (e.g. "sRGB levels").  The map's pixels are pasted unchanged at rows 0..H-1, columns
    0..W-1."""
    from PIL import Image, ImageDraw, ImageFont

    h, w = heat.shape[:2]
    canvas = np.empty((max(h, FONT_SIZE + 2) + FONT_SIZE + 4, w + GAP + BAR_W + LABELS_W, 3),
                      np.uint8)
    canvas[:] = PAPER
    canvas[:h, :w] = heat
    levels = np.linspace(top, 0, h)[:, None].repeat(BAR_W, axis=1)
    canvas[:h, w + GAP:w + GAP + BAR_W] = heat_rgb(levels, top)
    img = Image.fromarray(canvas)
    draw, font = ImageDraw.Draw(img), ImageFont.load_default(size=FONT_SIZE)
    x = w + GAP + BAR_W
    for level in sorted({0, top // 2, top}):
        y = round((1 - level / max(top, 1)) * (h - 1))
        draw.line([(x, y), (x + 3, y)], fill=INK)
        draw.text((x + 5, min(max(y - FONT_SIZE // 2 - 1, 0), h - FONT_SIZE)), str(level),
                  fill=INK, font=font)
    draw.text((1, canvas.shape[0] - FONT_SIZE - 3), f"|a - b| in {unit}", fill=INK, font=font)
    return np.asarray(img)


def heatmap_png(path, error: np.ndarray, only_a, only_b, unit: str) -> Path:
    """Write ``error`` (H, W) levels as a heat-map PNG with its colour bar (scaled to the
    largest error; see :func:`with_colour_bar`), atomically and tagged sRGB."""
    from PIL import Image

    top = int(np.max(error)) if np.size(error) else 0
    pixels = with_colour_bar(heat_rgb(error, top, only_a, only_b), top, unit)
    return atomic_write(Path(path), lambda f: Image.fromarray(pixels, "RGB").save(
        f, **pil_png(srgb=True)))

"""Labelled picture panels: images on a grid, captions above them, colour bars beside
heat-maps.  Image pixels are pasted unchanged (no scaling), so a panel can be checked
pixel by pixel against the frames and diffs it shows.

Text uses Pillow's built-in scalable font (``ImageFont.load_default(size=...)``, Pillow 10.1+;
nothing is downloaded).  That font has no glyphs for U+2212 and friends: captions are ASCII.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from glshade.frame import atomic_write, pil_png
from glshade.pixeldiff import heat_rgb

FONT_SIZE = 13
LINE = FONT_SIZE + 5       # caption line height, px
MARGIN = 10                # around the panel and between cells, px
BAR_W = 12                 # colour bar width, px
BAR_TEXT = 40              # room for tick labels right of the bar, px
BACKGROUND = (255, 255, 255)
INK = (20, 20, 20)


def levels_from_heat(rgb: np.ndarray, top: int) -> np.ndarray:
    """Invert :func:`heat_rgb` (no cyan / magenta): (H, W) int levels, exact for top <= 255
    (the channel sum is 765 * level / top, each channel rounded by at most 0.5)."""
    total = np.asarray(rgb, dtype=np.int64).sum(axis=-1)
    return np.rint(total * max(int(top), 1) / 765.0).astype(np.int64)


@dataclass
class Cell:
    """One picture of a panel: ``image`` (h, w, 3) uint8, caption ``lines`` above it, and for
    a heat-map the level ``bar_top`` at the top of its colour bar (0 at the bottom)."""

    name: str
    image: np.ndarray
    lines: list[str] = field(default_factory=list)
    bar_top: int | None = None


def font(size: int = FONT_SIZE):
    """Pillow's built-in font at ``size`` px."""
    from PIL import ImageFont

    return ImageFont.load_default(size=size)


def layout(rows: list[list[Cell]], title_lines: int = 1) -> tuple[tuple[int, int], dict]:
    """((width, height) of the panel, {cell name: (x0, y0, x1, y1) of its image}).
    Columns are as wide as their widest image (plus a colour bar where one has it)."""
    ncols = max(len(r) for r in rows)
    widths = [0] * ncols
    for r in rows:
        for j, c in enumerate(r):
            extra = BAR_W + 4 + BAR_TEXT if c.bar_top is not None else 0
            widths[j] = max(widths[j], c.image.shape[1] + extra)
    boxes, y = {}, MARGIN + title_lines * LINE
    for r in rows:
        caption = max(len(c.lines) for c in r) * LINE
        x = MARGIN
        for j, c in enumerate(r):
            h, w = c.image.shape[:2]
            boxes[c.name] = (x, y + caption, x + w, y + caption + h)
            x += widths[j] + MARGIN
        y += caption + max(c.image.shape[0] for c in r) + MARGIN
    return (MARGIN + sum(w + MARGIN for w in widths), y), boxes


def compose(rows: list[list[Cell]], title: list[str]) -> tuple[np.ndarray, dict]:
    """The panel as (H, W, 3) uint8 and the image boxes of :func:`layout`."""
    from PIL import Image, ImageDraw

    (width, height), boxes = layout(rows, len(title))
    canvas = np.empty((height, width, 3), np.uint8)
    canvas[:] = BACKGROUND
    for r in rows:
        for c in r:
            x0, y0, x1, y1 = boxes[c.name]
            canvas[y0:y1, x0:x1] = c.image
            if c.bar_top is not None:
                levels = np.linspace(c.bar_top, 0, y1 - y0)[:, None].repeat(BAR_W, axis=1)
                canvas[y0:y1, x1 + 4:x1 + 4 + BAR_W] = heat_rgb(levels, c.bar_top)
    img = Image.fromarray(canvas)
    draw, f = ImageDraw.Draw(img), font()
    for i, text in enumerate(title):
        draw.text((MARGIN, MARGIN + i * LINE), text, fill=INK, font=f)
    for r in rows:
        caption = max(len(c.lines) for c in r) * LINE
        for c in r:
            x0, y0, x1, y1 = boxes[c.name]
            for i, text in enumerate(c.lines):
                draw.text((x0, y0 - caption + i * LINE), text, fill=INK, font=f)
            if c.bar_top is not None:
                _ticks(draw, f, c.bar_top, x1 + 4 + BAR_W, y0, y1)
    return np.asarray(img), boxes


def _ticks(draw, f, top: int, x: int, y0: int, y1: int) -> None:
    """Tick marks and level labels at 0, top / 2 and top right of a colour bar."""
    for level in sorted({0, top // 2, top}):
        y = y0 + round((1 - level / max(top, 1)) * (y1 - y0 - 1))
        draw.line([(x, y), (x + 3, y)], fill=INK)
        draw.text((x + 5, min(max(y - FONT_SIZE // 2 - 2, y0 - 2), y1 - FONT_SIZE)), str(level),
                  fill=INK, font=f)


def write_panel_png(rows: list[list[Cell]], head: list[str], path, srgb: bool = True) -> dict:
    """Compose ``rows`` under the ``head`` lines and write the PNG atomically, tagged as
    ``srgb`` or linear (as its images were quantised); returns the {cell name: (x0, y0, x1,
    y1)} boxes of the images."""
    from pathlib import Path

    from PIL import Image

    pixels, boxes = compose(rows, head)
    atomic_write(Path(path), lambda f: Image.fromarray(pixels).save(f, **pil_png(srgb)))
    return boxes

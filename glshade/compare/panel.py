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
    a heat-map the level ``bar_top`` at the top of its colour bar (0 at the bottom).

    Captions wrap at word boundaries to the cell's column width.  ``room``, where given, is
    the widest the captions of this kind of cell can be (their numbers at their widest): the
    row reserves the lines it wraps to, so the image boxes depend on the image size only, not
    on the numbers (``panel_boxes`` of the compare modules builds them from the same room)."""

    name: str
    image: np.ndarray
    lines: list[str] = field(default_factory=list)
    bar_top: int | None = None
    room: list[str] | None = None


def font(size: int = FONT_SIZE):
    """Pillow's built-in font at ``size`` px."""
    from PIL import ImageFont

    return ImageFont.load_default(size=size)


def wrap(text: str, width: int, f=None) -> list[str]:
    """``text`` broken at spaces into lines at most ``width`` px wide in font ``f`` (default
    :func:`font`); a word wider than that on its own is broken between characters."""
    f = f or font()
    lines: list[str] = []
    for word in text.split(" "):
        line = f"{lines[-1]} {word}" if lines else word
        if lines and f.getlength(line) <= width:
            lines[-1] = line
            continue
        while f.getlength(word) > width and len(word) > 1:
            cut = max(1, max(n for n in range(1, len(word) + 1)
                             if n == 1 or f.getlength(word[:n]) <= width))
            lines.append(word[:cut])
            word = word[cut:]
        lines.append(word)
    return lines or [""]


def _column_widths(rows: list[list[Cell]]) -> list[int]:
    widths = [0] * max(len(r) for r in rows)
    for r in rows:
        for j, c in enumerate(r):
            extra = BAR_W + 4 + BAR_TEXT if c.bar_top is not None else 0
            widths[j] = max(widths[j], c.image.shape[1] + extra)
    return widths


def wrapped(c: Cell, width: int) -> list[str]:
    """The caption lines of ``c`` wrapped to ``width`` px."""
    return [part for line in c.lines for part in wrap(line, width)]


def _caption_lines(c: Cell, width: int) -> int:
    """Lines the caption of ``c`` takes in a column ``width`` px wide: its room's, or its own."""
    reserved = [p for line in c.room for p in wrap(line, width)] if c.room is not None else []
    return max(len(reserved), len(wrapped(c, width)))


def layout(rows: list[list[Cell]], title_lines: int = 1) -> tuple[tuple[int, int], dict]:
    """((width, height) of the panel, {cell name: (x0, y0, x1, y1) of its image}).
    Columns are as wide as their widest image (plus a colour bar where one has it); each row's
    captions take the lines the widest of them wraps to (see :class:`Cell`)."""
    widths = _column_widths(rows)
    boxes, y = {}, MARGIN + title_lines * LINE
    for r in rows:
        caption = max(_caption_lines(c, widths[j]) for j, c in enumerate(r)) * LINE
        x = MARGIN
        for j, c in enumerate(r):
            h, w = c.image.shape[:2]
            boxes[c.name] = (x, y + caption, x + w, y + caption + h)
            x += widths[j] + MARGIN
        y += caption + max(c.image.shape[0] for c in r) + MARGIN
    return (MARGIN + sum(w + MARGIN for w in widths), y), boxes


def caption_boxes(rows: list[list[Cell]], title: list[str]) -> list[tuple[float, ...]]:
    """(x0, y0, x1, y1) of every line of text :func:`compose` draws (title and captions), as
    Pillow measures it: for checking that none overlaps another or leaves the panel."""
    widths = _column_widths(rows)
    f = font()
    (_, _), boxes = layout(rows, len(title))
    out = [tuple(float(v) for v in f.getbbox(t)) for t in title]
    out = [(MARGIN + x0, MARGIN + i * LINE + y0, MARGIN + x1, MARGIN + i * LINE + y1)
           for i, (x0, y0, x1, y1) in enumerate(out) if x1 > x0]
    for r in rows:
        caption = max(_caption_lines(c, widths[j]) for j, c in enumerate(r)) * LINE
        for j, c in enumerate(r):
            bx, by = boxes[c.name][:2]
            for i, text in enumerate(wrapped(c, widths[j])):
                x0, y0, x1, y1 = f.getbbox(text)
                if x1 > x0:
                    top = by - caption + i * LINE
                    out.append((bx + x0, top + y0, bx + x1, top + y1))
    return out


def compose(rows: list[list[Cell]], title: list[str]) -> tuple[np.ndarray, dict]:
    """The panel as (H, W, 3) uint8 and the image boxes of :func:`layout`."""
    from PIL import Image, ImageDraw

    (width, height), boxes = layout(rows, len(title))
    width = max([width] + [2 * MARGIN + int(np.ceil(font().getlength(t))) for t in title])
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
    widths = _column_widths(rows)
    for r in rows:
        caption = max(_caption_lines(c, widths[j]) for j, c in enumerate(r)) * LINE
        for j, c in enumerate(r):
            x0, y0, x1, y1 = boxes[c.name]
            for i, text in enumerate(wrapped(c, widths[j])):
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

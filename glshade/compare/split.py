"""``glshade compare --split DIR``: the panel's pictures as separate files, for a report's
subfigures, and its numbers as JSON.

Files: ``gouraud.png`` and ``phong.png`` (the GL frames, exactly as in the panel: sRGB or
linear levels, tagged so, with their coverage chunk: ``glshade diff gouraud.png phong.png``
prints the figure ``numbers.json`` holds), ``diff.png`` (the |Gouraud - Phong| heat-map with
its colour bar in 8-bit levels and a two-line caption), and with the reference also
``reference_gouraud.png``, ``reference_phong.png`` and ``gl_vs_reference.png``;
``numbers.json`` (:func:`numbers`).
Every file is written atomically.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from glshade.compare.panel import Cell, write_panel_png
from glshade.compare.shading import SHADINGS, Comparison, cells, region_stats
from glshade.frame import atomic_write, pil_png
from glshade.pixeldiff import DiffReport

FILE_NAMES = {"gouraud_vs_phong": "diff", "reference gouraud": "reference_gouraud",
              "reference phong": "reference_phong", "gl_vs_reference": "gl_vs_reference"}


def error_numbers(error: np.ndarray, where: np.ndarray) -> dict:
    """max, p99 (levels) and % of the ``where`` pixels above 1 and 5 levels of (H, W) int
    ``error`` (8-bit levels), with the pixel count."""
    s = region_stats(error, where)
    s["p99"] = float(np.percentile(error[where], 99)) if s["pixels"] else 0.0
    return s


def reference_numbers(rep: DiffReport) -> dict:
    """GL against the reference of one shading: interior and silhouette maxima, pixels at 1
    level, coverage mismatches, and whether the accuracy targets hold."""
    return {"interior_max": int(rep.interior.max), "interior_at_1": int(rep.interior.at_1),
            "silhouette_max": int(rep.silhouette.max),
            "coverage_mismatches": int(rep.coverage_mismatches),
            "within_targets": not rep.failures()}


def numbers(c: Comparison) -> dict:
    """The comparison's numbers: size (width, height), triangles, renderer, GL ms per frame per
    shading, |Gouraud - Phong| over the pixels both images cover (:func:`error_numbers`, in the
    levels the comparison measured -- ``levels`` "sRGB" by default, as the panel shows -- with
    ``over_1_pixels`` and ``figure``: ``DiffReport.figure()``, the line ``glshade compare``
    prints and ``glshade diff`` of the split PNGs and ``gs.diff`` give), its worst pixel, and
    GL vs reference per shading when it was rendered."""
    gp = c.gouraud_vs_phong
    both = gp.mask_a & gp.mask_b
    if gp.ambiguous_at is not None:
        both &= ~gp.ambiguous_at
    figure = gp.covered
    out = {"size": list(c.size), "triangles": c.triangles, "renderer": c.renderer,
           "ms_per_frame": {sh: round(c.ms[sh], 4) for sh in SHADINGS},
           "gouraud_vs_phong": {**error_numbers(gp.error, both),
                                "encoding": f"8-bit {gp.levels} levels",
                                "levels": gp.levels, "over": "pixels both images cover",
                                "over_1_pixels": figure.at_2_or_more,
                                "figure": gp.figure()},
           "worst_pixel": gp.worst or None}
    if c.vs_reference:
        out["gl_vs_reference"] = {sh: reference_numbers(rep) for sh, rep in
                                  c.vs_reference.items()}
        out["reference_ms"] = {sh: round(c.ms["reference " + sh], 1) for sh in c.vs_reference}
    return out


def write_split(c: Comparison, folder, srgb: bool = False) -> dict[str, Path]:
    """Write the files of the module docstring into ``folder`` (created); returns {cell name
    or "numbers": path}."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    written = {}
    frames = {**c.frames, **{f"reference {sh}": f for sh, f in c.references.items()}}
    for cell in (cell for row in cells(c, srgb) for cell in row):
        path = folder / f"{FILE_NAMES.get(cell.name, cell.name)}.png"
        if cell.name in frames:      # the panel's pixels, and the coverage (glshade diff)
            written[cell.name] = frames[cell.name].save(path, srgb=srgb)
        else:
            written[cell.name] = _write_cell(cell, path, srgb)
    text = json.dumps(numbers(c), indent=2) + "\n"
    written["numbers"] = atomic_write(folder / "numbers.json", lambda f: f.write(text.encode()))
    return written


def _write_cell(cell: Cell, path: Path, srgb: bool) -> Path:
    """A frame as its bare pixels; a heat-map with its caption and colour bar (display
    colours: tagged sRGB)."""
    from PIL import Image

    if cell.bar_top is None:
        return atomic_write(path, lambda f: Image.fromarray(cell.image, "RGB").save(
            f, **pil_png(srgb)))
    write_panel_png([[cell]], [], path, srgb=True)
    return path

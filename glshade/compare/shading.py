"""``glshade compare``: Gouraud against Phong on one scene, as one labelled panel and a short
text summary; with ``reference=True`` also the NumPy reference of both and its difference
from GL.

Panel (row 1): Gouraud | Phong | |Gouraud - Phong| heat-map with a colour bar in 8-bit levels:
sRGB levels by default (what the panel shows, and what ``glshade diff`` of two sRGB renders
measures), linear with ``srgb=False``.  The figure printed is ``DiffReport.figure()``: over
the pixels both images cover, as ``glshade diff``, ``glshade view`` and ``gs.diff`` give it.
Row 2 (reference): reference Gouraud | reference Phong | |GL - reference| (the larger of the
two shadings' errors per pixel).  Every heat-map pixel is ``gs.diff(...).error`` coloured by
:func:`glshade.compare.panel.heat_rgb`, scaled to that map's own maximum.
"""
from __future__ import annotations

import statistics
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from glshade.compare.panel import Cell, heat_rgb, layout, write_panel_png
from glshade.frame import Frame, quantize
from glshade.gl.renderer import Renderer
from glshade.model.reprs import compact_repr
from glshade.model.scene import Scene
from glshade.pixeldiff import DiffReport, diff
from glshade.reference.renderer import render_reference
from glshade.typing import Shading, ShadingChoice

DEFAULT_SCENE = Path(__file__).resolve().parent / "scenes" / "highlight_miss.toml"
SHADINGS: tuple[Shading, ...] = ("gouraud", "phong")
TITLE_LINES = 2


@dataclass
class Comparison:
    """Frames, timings and diffs of one comparison.

    frames: {"gouraud", "phong"} -> GL Frame; references: same keys -> reference Frame (or
    empty).  ms: per-frame milliseconds (GL: median of warm frames; reference: one frame).
    gouraud_vs_phong: gs.diff(gouraud, phong, srgb=srgb).  vs_reference: shading ->
    gs.diff(GL, ref) (linear levels: the oracle's rule).
    owner: (H, W) index of the mesh seen at each pixel, -1 for background.
    """

    __repr__ = compact_repr   # shapes, not values

    scene: Scene
    size: tuple[int, int]
    renderer: str
    frames: dict
    ms: dict
    gouraud_vs_phong: DiffReport
    owner: np.ndarray
    references: dict = field(default_factory=dict)
    vs_reference: dict = field(default_factory=dict)

    @property
    def triangles(self) -> int:
        return sum(m.triangle_count for m in self.scene.meshes)


def run(scene: Scene, size, *, reference: bool = False, device: int | None = None,
        repeats: int = 5, samples: int = 1, srgb: bool = True) -> Comparison:
    """Render ``scene`` with Gouraud and Phong (GL with ``samples`` MSAA samples; ``repeats``
    warm frames timed, median) and, with ``reference``, with the NumPy reference too.
    srgb: measure |Gouraud - Phong| in sRGB levels (else linear)."""
    frames: dict[str, Frame] = {}
    ms: dict[str, float] = {}
    with Renderer(size=size, device=device, samples=samples) as r:
        for shading in SHADINGS:
            frames[shading], ms[shading] = timed_render(r, scene, shading, repeats)
        owner = _owners(r, scene)
        name = r.info["GL_RENDERER"]
    c = Comparison(scene, (r.size[0], r.size[1]), name, frames, ms,
                   diff(frames["gouraud"], frames["phong"], srgb=srgb), owner)
    if reference:
        for shading in SHADINGS:
            t = time.perf_counter()
            c.references[shading] = render_reference(scene, shading, c.size)
            ms[f"reference {shading}"] = 1e3 * (time.perf_counter() - t)
            c.vs_reference[shading] = diff(frames[shading], c.references[shading])
    return c


def timed_render(r: Renderer, scene: Scene, shading: ShadingChoice,
                 repeats: int) -> tuple[Frame, float]:
    """The first frame of ``scene`` (compiles and uploads) and the median ms of ``repeats``
    more (at least one)."""
    frame = r.render(scene, shading, depth=False)  # compile and upload; the frame shown
    times = []
    for _ in range(max(repeats, 1)):
        t = time.perf_counter()
        r.render(scene, shading, depth=False)
        times.append(1e3 * (time.perf_counter() - t))
    return frame, statistics.median(times)


def _owners(r: Renderer, scene: Scene) -> np.ndarray:
    """(H, W) int: which mesh is nearest at each pixel (each drawn alone), -1 where none."""
    if len(scene.meshes) == 1:
        return np.where(r.render(scene, "flat", depth=False).mask, 0, -1)
    depths = np.stack([_depth(r.render(scene.replace(meshes=[m]), "flat", depth=True))
                       for m in scene.meshes])
    return np.where(np.isfinite(depths).any(axis=0), np.argmin(depths, axis=0), -1)


def _depth(frame: Frame) -> np.ndarray:
    depth = frame.depth
    assert depth is not None  # rendered with depth=True
    return depth


def region_stats(error: np.ndarray, where: np.ndarray) -> dict:
    """max, and % of the ``where`` pixels above 1 and 5 levels, of (H, W) ``error``."""
    n = int(where.sum())
    e = error[where]
    return {"pixels": n, "max": int(e.max()) if n else 0,
            "over_1": 100.0 * float((e > 1).sum()) / max(n, 1),
            "over_5": 100.0 * float((e > 5).sum()) / max(n, 1)}


def summary(c: Comparison) -> str:
    """The text ``glshade compare`` prints: where the largest Gouraud-Phong difference is,
    how big, what fraction of pixels differ by more than 1 and 5 levels (overall, per mesh)."""
    gp = c.gouraud_vs_phong
    s = region_stats(gp.error, gp.mask_a & gp.mask_b)
    lines = [f"compare: {c.size[0]}x{c.size[1]}, {c.triangles} triangles, {c.renderer}"]
    lines += [f"  {sh:8s} {c.ms[sh]:7.2f} ms/frame (GL, median of warm frames)"
              for sh in SHADINGS]
    w = gp.worst
    where = "nowhere" if not w else f"at (row {w['row']}, col {w['col']})"
    if w and c.owner[w["row"], w["col"]] >= 0:
        where += f" on {c.scene.meshes[c.owner[w['row'], w['col']]].name}"
    lines.append(f"  |Gouraud - Phong|: {gp.figure()}")
    lines.append(f"    largest {where}; {s['over_5']:.2f} % of those pixels differ by > 5 levels")
    for i, mesh in enumerate(c.scene.meshes if len(c.scene.meshes) > 1 else ()):
        m = region_stats(gp.error, c.owner == i)
        lines.append(f"    {mesh.name} ({mesh.triangle_count} triangles): max {m['max']} "
                     f"{gp.levels} levels, {m['over_1']:.2f} % > 1, {m['over_5']:.2f} % > 5")
    lines += [reference_line(shading, rep, c.ms["reference " + shading])
              for shading, rep in c.vs_reference.items()]
    return "\n".join(lines)


def reference_line(name: str, rep: DiffReport, reference_ms: float) -> str:
    """One summary line of a GL-vs-reference diff."""
    return (f"  GL vs reference, {name} ({rep.levels} levels): interior max {rep.interior.max}, "
            f"{rep.interior.at_1} px at 1 level; silhouette max {rep.silhouette.max}; "
            f"{rep.coverage_mismatches} coverage mismatches; reference {reference_ms:.0f} ms")


def _gl_caption(sh: str, triangles, ms) -> list[str]:
    return [f"{sh.capitalize()}, GL ({'per-vertex' if sh == 'gouraud' else 'per-fragment'} "
            "lighting)", f"{triangles} triangles, {ms} ms/frame"]


def _heat_caption(levels: str, top, over_1, over_5) -> list[str]:
    return [f"|Gouraud - Phong|, {levels} levels", f"max {top}, {over_1} % > 1, {over_5} % > 5"]


def _ref_caption(sh: str, ms, top, at_1, levels: str = "linear") -> list[str]:
    return [f"{sh.capitalize()}, NumPy reference, {ms} ms",
            f"vs GL: interior max {top} {levels} levels, {at_1} px at 1"]


def _gl_ref_caption(top, mismatches) -> list[str]:
    return ["|GL - reference|, linear levels", f"max {top}, {mismatches} coverage mismatches"]


#: each caption at its widest (the numbers' widest), the room its row reserves (panel.Cell)
ROOM = {"gouraud": _gl_caption("gouraud", "88888888", "8888.88"),
        "phong": _gl_caption("phong", "88888888", "8888.88"),
        "gouraud_vs_phong": _heat_caption("linear", 255, "100.0", "100.0"),
        "reference gouraud": _ref_caption("gouraud", "8888888", 255, "8888888"),
        "reference phong": _ref_caption("phong", "8888888", 255, "8888888"),
        "gl_vs_reference": _gl_ref_caption(255, "8888888")}


def cells(c: Comparison, srgb: bool = False) -> list[list[Cell]]:
    """The panel's rows of cells (see the module docstring)."""
    gp = c.gouraud_vs_phong
    s = region_stats(gp.error, gp.mask_a & gp.mask_b)
    row = [Cell(sh, quantize(c.frames[sh].color, srgb),
                _gl_caption(sh, c.triangles, f"{c.ms[sh]:.2f}"), room=ROOM[sh])
           for sh in SHADINGS]
    row.append(Cell("gouraud_vs_phong", heat_rgb(gp.error, s["max"], gp.mismatch & gp.mask_a,
                                                 gp.mismatch & gp.mask_b),
                    _heat_caption(gp.levels, s["max"], f"{s['over_1']:.1f}",
                                  f"{s['over_5']:.1f}"),
                    bar_top=s["max"], room=ROOM["gouraud_vs_phong"]))
    if not c.references:
        return [row]
    ref_row = []
    for sh in SHADINGS:
        rep = c.vs_reference[sh]
        ref_row.append(Cell(f"reference {sh}", quantize(c.references[sh].color, srgb),
                            _ref_caption(sh, f"{c.ms['reference ' + sh]:.0f}",
                                         rep.interior.max, rep.interior.at_1, rep.levels),
                            room=ROOM[f"reference {sh}"]))
    reps = list(c.vs_reference.values())
    err = np.maximum.reduce([r.error for r in reps])
    only_a = np.logical_or.reduce([r.mismatch & r.mask_a for r in reps])
    only_b = np.logical_or.reduce([r.mismatch & r.mask_b for r in reps])
    top = int(err.max())
    ref_row.append(Cell("gl_vs_reference", heat_rgb(err, top, only_a, only_b),
                        _gl_ref_caption(top, sum(r.coverage_mismatches for r in reps)),
                        bar_top=top, room=ROOM["gl_vs_reference"]))
    return [row, ref_row]


def blank_rows(size, reference: bool) -> list[list[Cell]]:
    """The panel's rows with blank images of (width, height) ``size`` and each cell's room
    for its caption: the layout of every panel of that size."""
    blank = np.zeros((size[1], size[0], 3), np.uint8)
    names = [["gouraud", "phong", "gouraud_vs_phong"]]
    if reference:
        names.append(["reference gouraud", "reference phong", "gl_vs_reference"])
    return [[Cell(n, blank, [], 0 if j == 2 else None, room=ROOM[n]) for j, n in enumerate(r)]
            for r in names]


def panel_boxes(size, reference: bool) -> dict:
    """{cell name: (x0, y0, x1, y1)} of each image in the panel of (width, height) ``size``
    images (cell names: gouraud, phong, gouraud_vs_phong; reference gouraud, reference phong,
    gl_vs_reference)."""
    return layout(blank_rows(size, reference), TITLE_LINES)[1]


def write_panel(c: Comparison, path, srgb: bool = False, title: str = "") -> dict:
    """Write the panel PNG atomically; returns its image boxes (as :func:`panel_boxes`)."""
    head = [title or "Gouraud vs Phong",
            f"{c.size[0]}x{c.size[1]} per image, {c.renderer}, "
            f"{'sRGB' if srgb else 'linear'} PNG"]
    return write_panel_png(cells(c, srgb), head, path, srgb)

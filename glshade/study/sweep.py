"""The study: |Gouraud - Phong| and GL time over refinement levels x shininess values.

One cell per (level, shininess): ``glshade compare`` on that scene (Gouraud and Phong on GL,
median ms of warm frames; with ``reference`` both again on the NumPy reference), summarised as
one :class:`Row`.  The error is in 8-bit sRGB levels (as ``glshade compare`` measures and its
pictures show; linear with ``srgb=False``) over the pixels both shadings cover, against Phong
*at the same level* (with midpoint subdivision Phong's image
does not change with the level; with Loop the surface itself moves).
"""
from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path

from glshade.compare import shading as compare
from glshade.compare.split import error_numbers, write_split
from glshade.model.scene import Scene
from glshade.study.refine import scene_levels, triangle_count, with_shininess

LEVELS = (0, 1, 2)
SHININESS = (10.0, 40.0, 160.0)
SIZE = (256, 256)


@dataclass
class Row:
    """One cell.  level: subdivisions; shininess: ns; triangles; gouraud_ms, phong_ms: GL ms
    per frame (median of warm frames); max, p99 (levels), over_1, over_5 (% of covered pixels)
    of |Gouraud - Phong|, over ``pixels`` covered pixels; reference_max: the largest GL vs
    reference difference over both shadings (levels; None without the reference),
    coverage_mismatches, within_targets: GL and the reference agree within the accuracy
    targets; images: the cell's folder (relative to the study's)."""

    level: int
    shininess: float
    triangles: int
    gouraud_ms: float
    phong_ms: float
    max: int
    p99: float
    over_1: float
    over_5: float
    pixels: int
    reference_max: int | None = None
    coverage_mismatches: int | None = None
    within_targets: bool | None = None
    images: str = ""


@dataclass
class Study:
    """The rows, and what was swept: subdivision method, size (W, H), renderer, encoding."""

    rows: list[Row]
    subdivision: str
    size: tuple[int, int]
    renderer: str
    source: str
    encoding: str = "8-bit sRGB levels"
    meta: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        return {"source": self.source, "subdivision": self.subdivision,
                "size": list(self.size), "renderer": self.renderer, "encoding": self.encoding,
                **self.meta, "rows": [asdict(r) for r in self.rows]}


def run(scene: Scene | Callable[[int], Scene], *, levels=LEVELS, shininess=SHININESS,
        subdivision: str = "midpoint", size=SIZE, repeats: int = 3, reference: bool = True,
        images: Path | None = None, srgb: bool = True, progress: bool = False,
        device: int | None = None, source: str = "scene") -> Study:
    """Sweep ``levels`` x ``shininess`` (see the module docstring).  images: a folder to write
    each cell's pictures and numbers into (``L{level}-ns{ns}/``, as ``compare --split``), or
    None.  progress: a tqdm bar on stderr, one step per cell."""
    from tqdm import tqdm

    ns_values = [float(v) for v in shininess]
    if not ns_values or min(ns_values) < 0:
        raise ValueError(f"shininess: expected values >= 0, got {list(shininess)}")
    levels = sorted({int(n) for n in levels})
    rows, renderer = [], ""
    bar = tqdm(total=len(levels) * len(ns_values), desc="study", unit="cell", file=sys.stderr,
               disable=not progress, leave=False)
    for level, refined in scene_levels(scene, levels, subdivision):
        for ns in ns_values:
            bar.set_postfix_str(f"level {level}, ns {ns:g}, {triangle_count(refined)} triangles")
            c = compare.run(with_shininess(refined, ns), tuple(size), reference=reference,
                            device=device, repeats=repeats, srgb=srgb)
            renderer = c.renderer
            folder = f"L{level}-ns{ns:g}"
            if images is not None:
                write_split(c, Path(images) / folder, srgb=srgb)
            rows.append(row_of(c, level, ns, folder if images is not None else ""))
            bar.update(1)
    bar.close()
    return Study(rows, subdivision, tuple(size), renderer, source,
                 encoding=f"8-bit {'sRGB' if srgb else 'linear'} levels")


def row_of(c: compare.Comparison, level: int, ns: float, images: str = "") -> Row:
    """The :class:`Row` of one cell's comparison."""
    gp = c.gouraud_vs_phong
    e = error_numbers(gp.error, gp.mask_a & gp.mask_b)     # the pixels both cover
    row = Row(level, ns, c.triangles, round(c.ms["gouraud"], 4), round(c.ms["phong"], 4),
              e["max"], e["p99"], round(e["over_1"], 4), round(e["over_5"], 4), e["pixels"],
              images=images)
    if c.vs_reference:
        reps = list(c.vs_reference.values())
        row.reference_max = max(max(r.interior.max, r.silhouette.max) for r in reps)
        row.coverage_mismatches = sum(r.coverage_mismatches for r in reps)
        row.within_targets = not any(r.failures() for r in reps)
    return row

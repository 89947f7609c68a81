"""``glshade compare --models``: one scene rendered with each specular model -- Phong
(R.V)^ns, Blinn (N.H)^ns and Cook-Torrance (Beckmann, Fresnel, G) -- side by side, same
materials, lights and camera, per-fragment (Phong) shading unless told otherwise.

Panel (row 1): one GL image per model, captioned with the model's formula, the first mesh's
parameters (ns for Phong / Blinn; roughness m, ior and Fresnel form for Cook-Torrance) and the
GL time per frame.  Row 2 (``reference=True``): |GL - reference| per model, a heat-map of
``gs.diff(...).error`` with its colour bar (the same cells as :mod:`glshade.compare.shading`).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from glshade.compare.panel import Cell, heat_rgb, layout, write_panel_png
from glshade.compare.shading import reference_line, timed_render
from glshade.frame import Frame, quantize
from glshade.gl.renderer import Renderer
from glshade.model.material import SPECULAR_MODELS
from glshade.model.scene import Scene
from glshade.pixeldiff import DiffReport, diff
from glshade.reference.renderer import render_reference
from glshade.typing import ShadingChoice

DEFAULT_SCENE = Path(__file__).resolve().parent / "scenes" / "models.toml"
MODELS = SPECULAR_MODELS            # ("phong", "blinn", "cook-torrance")
TITLES = {"phong": "Phong (R.V)^ns", "blinn": "Blinn (N.H)^ns",
          "cook-torrance": "Cook-Torrance F D G / (4 N.V)"}
TITLE_LINES = 2
#: each caption at its widest (numbers and parameters at theirs): the room its row reserves
ROOM = {model: [f"{TITLES[model]}, GL",
                "m 8.888, ior 8.888 (schlick F), ks 8.88/8.88/8.88, 8888.88 ms"]
        for model in MODELS}
REF_ROOM = ["|GL - reference|, linear levels",
            "max 255, 8888888 px at 1, 8888888 cov., ref. 8888888 ms"]


@dataclass
class ModelComparison:
    """GL frames (model -> Frame), ms per frame (model -> GL median of warm frames; "reference
    MODEL" -> one reference frame), and with a reference: model -> gs.diff(GL, reference)."""

    scene: Scene
    size: tuple[int, int]
    renderer: str
    shading: ShadingChoice
    frames: dict
    ms: dict
    vs_reference: dict = field(default_factory=dict)


def run(scene: Scene, size, *, shading: ShadingChoice = "phong", reference: bool = False,
        device: int | None = None, repeats: int = 5, samples: int = 1) -> ModelComparison:
    """Render ``scene`` once per specular model (GL; ``repeats`` warm frames timed, median)
    and, with ``reference``, with the NumPy reference too."""
    frames: dict[str, Frame] = {}
    ms: dict[str, float] = {}
    with Renderer(size=size, device=device, samples=samples) as r:
        for model in MODELS:
            variant = scene.replace(specular_model=model)
            frames[model], ms[model] = timed_render(r, variant, shading, repeats)
        name = r.info["GL_RENDERER"]
        size = tuple(r.size)
    c = ModelComparison(scene, size, name, shading, frames, ms)
    if reference:
        for model in MODELS:
            t = time.perf_counter()
            ref = render_reference(scene.replace(specular_model=model), shading, size)
            ms[f"reference {model}"] = 1e3 * (time.perf_counter() - t)
            c.vs_reference[model] = diff(frames[model], ref)
    return c


def parameters(scene: Scene, model: str) -> str:
    """The first mesh's specular parameters under ``model``, as a caption fragment."""
    m = scene.meshes[0].material
    ks = "ks " + ("/".join(f"{x:.2g}" for x in m.specular) if len(set(m.specular)) > 1
                  else f"{m.specular[0]:.2g}")
    if model == "cook-torrance":
        return f"m {m.roughness:g}, ior {m.ior:g} ({m.fresnel} F), {ks}"
    return f"ns {m.shininess:g}, {ks}"


def summary(c: ModelComparison) -> str:
    """The text ``glshade compare --models`` prints: per model its time, parameters and
    brightest pixel, and with a reference the GL-vs-reference figures."""
    lines = [f"compare --models: {c.size[0]}x{c.size[1]}, {c.shading} shading, "
             f"{sum(m.triangle_count for m in c.scene.meshes)} triangles, {c.renderer}"]
    for model in MODELS:
        peak = float(c.frames[model].color.max())
        lines.append(f"  {model:13s} {c.ms[model]:7.2f} ms/frame (GL, median of warm frames); "
                     f"{parameters(c.scene, model)}; brightest value {peak:.3f}")
    lines += [reference_line(model, rep, c.ms["reference " + model])
              for model, rep in c.vs_reference.items()]
    return "\n".join(lines)


def cells(c: ModelComparison, srgb: bool = False) -> list[list[Cell]]:
    """The panel's rows of cells (see the module docstring)."""
    row = [Cell(model, quantize(c.frames[model].color, srgb),
                [f"{TITLES[model]}, GL", f"{parameters(c.scene, model)}, "
                                         f"{c.ms[model]:.2f} ms"], room=ROOM[model])
           for model in MODELS]
    if not c.vs_reference:
        return [row]
    ref_row = []
    for model in MODELS:
        rep: DiffReport = c.vs_reference[model]
        top = int(rep.error.max())
        ref_row.append(Cell(f"{model} vs reference",
                            heat_rgb(rep.error, top, rep.mismatch & rep.mask_a,
                                     rep.mismatch & rep.mask_b),
                            [f"|GL - reference|, {rep.levels} levels",
                             f"max {top}, {rep.interior.at_1 + rep.silhouette.at_1} px at 1, "
                             f"{rep.coverage_mismatches} cov., ref. "
                             f"{c.ms['reference ' + model]:.0f} ms"], bar_top=top,
                            room=REF_ROOM))
    return [row, ref_row]


def panel_boxes(size, reference: bool) -> dict:
    """{cell name: (x0, y0, x1, y1)} of each image in the panel of (width, height) ``size``
    images (cell names: the models; with ``reference`` also "MODEL vs reference")."""
    blank = np.zeros((size[1], size[0], 3), np.uint8)
    rows = [[Cell(m, blank, [], room=ROOM[m]) for m in MODELS]]
    if reference:
        rows.append([Cell(f"{m} vs reference", blank, [], 0, room=REF_ROOM) for m in MODELS])
    return layout(rows, TITLE_LINES)[1]


def write_panel(c: ModelComparison, path, srgb: bool = False, title: str = "") -> dict:
    """Write the panel PNG atomically; returns its image boxes (as :func:`panel_boxes`)."""
    head = [title or "Phong vs Blinn vs Cook-Torrance",
            f"{c.size[0]}x{c.size[1]} per image, {c.shading} shading, {c.renderer}, "
            f"{'sRGB' if srgb else 'linear'} PNG"]
    return write_panel_png(cells(c, srgb), head, path, srgb)

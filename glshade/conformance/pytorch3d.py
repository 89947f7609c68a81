"""External conformance: compare glshade with PyTorch3D's own sphere-shading reference PNGs.

The scenes are built in :mod:`glshade.conformance.scenes` (re-exported here); :func:`compare`
states the rules.  ``python -m glshade.conformance [--backend gl|reference|both]`` prints the
Markdown report (docs/conformance.md is its output).
"""
from __future__ import annotations

import argparse
import os
import sys
from dataclasses import dataclass, replace
from functools import lru_cache
from pathlib import Path

import numpy as np

from glshade.conformance.scenes import (
    SIZE,
    Case,
    area_weighted_normals,
    camera_for,
    corner_edges,
    ico_sphere,
    parse_case,
    render_case,
    scene_for,
    sphere_mesh,
    window_vertices,
)
from glshade.frame import Frame
from glshade.gl.renderer import Renderer
from glshade.pixeldiff import DiffReport, diff
from glshade.version import __version__

__all__ = ["NEAR_EDGE_PX", "SIZE", "Case", "Result", "area_weighted_normals", "camera_for",
           "compare", "corner_edges", "data_dir", "erode", "floor_levels", "ico_sphere",
           "load_reference", "main", "markdown_table", "near_edge_mask", "parse_case",
           "render_case", "run_all", "scene_for", "sphere_mesh", "summary", "window_vertices"]

NEAR_EDGE_PX = 1.0 / 256.0   # GL snaps vertices to 1/256 px: closer centres are ties


def floor_levels(color: np.ndarray) -> np.ndarray:
    """(H, W, 3) uint8 ``floor(255 v)`` of float colour clamped to [0, 1], as the PNGs store."""
    c = np.clip(np.nan_to_num(np.asarray(color, np.float32)), 0.0, 1.0)
    return np.floor(c * np.float32(255.0)).astype(np.uint8)


def load_reference(path) -> np.ndarray:
    """(H, W, 3) uint8 levels of a reference PNG, row 0 = top."""
    from PIL import Image

    with Image.open(path) as im:
        return np.asarray(im.convert("RGB"))


def near_edge_mask(case: Case, size=SIZE, tol: float = NEAR_EDGE_PX) -> np.ndarray:
    """(H, W) bool: pixels whose centre lies within ``tol`` px of a projected mesh edge."""
    geometry = replace(case, file="", shading="", light_z=0.0, interpolation="")
    return _near_edge_mask(geometry, tuple(size), float(tol))


@lru_cache(maxsize=64)
def _near_edge_mask(case: Case, size: tuple, tol: float) -> np.ndarray:
    width, height = size
    win = window_vertices(case, size)
    edges = np.unique(corner_edges(sphere_mesh(case.level).faces), axis=0)
    out = np.zeros(height * width, dtype=bool)
    for chunk in np.array_split(edges, max(1, len(edges) // 4096)):
        a, b = win[chunk[:, 0]], win[chunk[:, 1]]                     # (E, 2)
        lo = np.maximum(np.ceil(np.minimum(a, b) - tol - 0.5), 0).astype(np.int64)
        hi = np.minimum(np.floor(np.maximum(a, b) + tol - 0.5), [width - 1, height - 1])
        n = np.maximum(hi.astype(np.int64) - lo + 1, 0)                # (E, 2) pixels in x, y
        count = n[:, 0] * n[:, 1]
        e = np.repeat(np.arange(len(chunk)), count)
        k = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
        x, y = lo[e, 0] + k % np.maximum(n[e, 0], 1), lo[e, 1] + k // np.maximum(n[e, 0], 1)
        p = np.stack([x + 0.5, y + 0.5], 1)
        ab = b[e] - a[e]
        t = np.clip(np.sum((p - a[e]) * ab, 1) / np.sum(ab * ab, 1), 0.0, 1.0)
        close = np.linalg.norm(p - (a[e] + t[:, None] * ab), axis=1) <= tol
        out[(height - 1 - y[close]) * width + x[close]] = True
    out = out.reshape(height, width)
    out.flags.writeable = False
    return out


@dataclass
class Result:
    """Agreement of one render with one reference PNG, in levels (1/255); see :func:`compare`.

    mismatches / near_edge: coverage mismatches away from / near an edge.  ties, tie_max:
    near-edge pixels covered by both that differ by > 1 level, and their largest error.
    interior_*: pixel count, max, mean and fraction exact.  whole_max: every pixel away from
    edges whose coverage agrees.  report: :func:`glshade.diff` of the floored images, for messages.
    """

    case: Case
    backend: str
    mismatches: int
    near_edge: int
    ties: int
    tie_max: int
    interior_pixels: int
    interior_max: int
    interior_mean: float
    interior_exact: float
    whole_max: int
    report: DiffReport

    def __str__(self) -> str:
        return (f"{self.case.file} [{self.backend}]: coverage mismatches {self.mismatches} "
                f"(+{self.near_edge} near-edge); interior {self.interior_pixels} px max "
                f"{self.interior_max} mean {self.interior_mean:.4f} "
                f"({100 * self.interior_exact:.2f} % exact); edge ties {self.ties} (max "
                f"{self.tie_max}); whole-image max {self.whole_max}\n{self.report}")


def erode(mask: np.ndarray, radius: int = 2) -> np.ndarray:
    """(H, W) bool: pixels whose (2r+1)^2 neighbourhood is all True (outside counts True)."""
    h, w = mask.shape
    p = np.pad(mask, radius, constant_values=True)
    out = mask.copy()
    for dr in range(-radius, radius + 1):
        for dc in range(-radius, radius + 1):
            out &= p[radius + dr:radius + dr + h, radius + dc:radius + dc + w]
    return out


def compare(case: Case, frame: Frame, reference: np.ndarray) -> Result:
    """Compare a frame of ``case`` with its PNG's levels ``reference`` (H, W, 3) uint8.

    The PNGs store ``floor(255 v)``, so the frame's float colour is floored too.  Pixels whose
    centre lies within 1/256 px of a projected edge are ties the two rasterisers may break
    differently (coverage, or which of two flat faces): they are left out of every statistic
    and counted apart.  Interior: covered by both, eroded 2 px (5 x 5 square).
    """
    ours = floor_levels(frame.color)
    ref_mask = reference.any(axis=2)
    near = near_edge_mask(case, frame.size)
    mismatch = frame.mask != ref_mask
    err = np.abs(ours.astype(np.int16) - reference.astype(np.int16)).max(axis=2)
    tie = near & ~mismatch & (err > 1)
    e_in = err[erode(frame.mask & ref_mask) & ~near]
    report = diff(ours, reference, mask_a=frame.mask, mask_b=ref_mask)
    return Result(case, frame.backend, int((mismatch & ~near).sum()),
                  int((mismatch & near).sum()), int(tie.sum()), int(err[tie].max(initial=0)),
                  int(e_in.size), int(e_in.max(initial=0)),
                  float(e_in.mean()) if e_in.size else 0.0,
                  float((e_in == 0).mean()) if e_in.size else 1.0,
                  int(err[~mismatch & ~near].max(initial=0)), report)


def data_dir(path=None) -> Path:
    """The reference PNG folder: ``path``, $GLSHADE_PYTORCH3D_DATA, ./tests/data/pytorch3d, or
    the source tree's tests/data/pytorch3d."""
    candidates = [path, os.environ.get("GLSHADE_PYTORCH3D_DATA"), "tests/data/pytorch3d",
                  Path(__file__).resolve().parents[1] / "tests" / "data" / "pytorch3d"]
    for c in candidates:
        if c and any(Path(c).glob("test_simple_sphere_*.png")):
            return Path(c)
    raise FileNotFoundError("no PyTorch3D reference PNGs in " +
                            ", ".join(str(c) for c in candidates if c) + "; pass --data DIR")


def run_all(files, backend: str = "gl", renderer=None) -> list[Result]:
    """Render (once per distinct scene) and compare every PNG path in ``files``."""
    frames, out = {}, []
    for f in files:
        case = parse_case(f)
        if case.render_key not in frames:
            frames[case.render_key] = render_case(case, backend, renderer)
        out.append(compare(case, frames[case.render_key], load_reference(f)))
    return out


def markdown_table(results) -> str:
    """One Markdown table row per result."""
    rows = ["| image | shading | camera | PNG interp. | coverage mismatches | near-edge "
            "coverage px | interior max / mean | interior exact | edge ties > 1 (max) | "
            "whole-image max |", "|---|---|---|---|---:|---:|---|---:|---:|---:|"]
    for r in results:
        c = r.case
        cam = c.camera + " elevated" * bool(c.elevation) + f" d={c.distance:g}" * (c.scene == "B")
        rows.append(f"| {c.file[19:-4]} | {c.shading} | {cam} | {c.interpolation} | "
                    f"{r.mismatches} | {r.near_edge} | {r.interior_max} / "
                    f"{r.interior_mean:.3f} | {100 * r.interior_exact:.3f} % | "
                    f"{r.ties} ({r.tie_max}) | {r.whole_max} |")
    return "\n".join(rows)


def summary(results) -> str:
    """One sentence: the worst value of every column over ``results``."""
    worst = lambda name: max(getattr(r, name) for r in results)
    return (f"Worst over {len(results)} images: coverage mismatches {worst('mismatches')}, "
            f"near-edge coverage px {worst('near_edge')}, interior max "
            f"{worst('interior_max')} (exact >= "
            f"{100 * min(r.interior_exact for r in results):.2f} %), whole-image max "
            f"{worst('whole_max')}, edge-tie max {worst('tie_max')}.")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m glshade.conformance", description=(
        "Compare glshade with PyTorch3D's simple-sphere reference images (Markdown out)."))
    parser.add_argument("--data", help="folder with the reference PNGs")
    parser.add_argument("--backend", choices=("gl", "reference", "both"), default="gl")
    args = parser.parse_args(argv)
    files = sorted(data_dir(args.data).glob("test_simple_sphere_*.png"))
    print(f"# Conformance: PyTorch3D simple-sphere reference images\n\nGenerated by "
          f"`python -m glshade.conformance --backend {args.backend}` (glshade "
          f"{__version__}).\n\n{_LEGEND}")
    for backend in ("gl", "reference") if args.backend == "both" else (args.backend,):
        if backend == "gl":
            with Renderer(size=SIZE) as renderer:
                title = f"GL backend ({renderer.info.get('GL_RENDERER', '?')})"
                results = run_all(files, "gl", renderer)
        else:
            title, results = "NumPy reference backend", run_all(files, "reference")
        print(f"## {title}\n\n{summary(results)}\n\n{markdown_table(results)}\n")
    return 0


_LEGEND = """\
Scenes, cameras, lights and quantisation as in `conformance/pytorch3d/SCENE.md`; the PNGs
(PyTorch3D, BSD licence) are in `tests/data/pytorch3d/`. Levels are 1/255; glshade's float
output is floored, `floor(255 v)`, as the PNGs were. Pixels whose centre lies within 1/256 px
of a projected triangle edge are ties that two rasterisers may break differently: they are left
out of every other column and counted as *near-edge coverage px* (coverage differs) and *edge
ties > 1* (both cover, the levels differ by more than 1: a pixel on the edge between two flat
faces may take either face's colour). *Interior*: covered by both, eroded 2 px; *exact*: the
fraction at 0 levels. *Whole-image max*: every pixel whose coverage agrees, background included.
*PNG interp.*: the 2020 (scene A) images were made with affine barycentrics, glshade always
interpolates perspective-correctly, so those rows measure what that difference costs. The one
5-7 level tie in the PerspectiveCameras elevated rows is pixel (203, 168), SCENE.md 6.3's
barycentric-epsilon quirk on a nearly edge-on silhouette triangle.
"""

if __name__ == "__main__":
    sys.exit(main())

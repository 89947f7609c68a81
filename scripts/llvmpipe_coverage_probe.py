"""Measure whether the reference rasterizer covers exactly the pixels this machine's llvmpipe
covers (docs/design.md, "llvmpipe"), at pixel centres on and next to edges included.

Batches of triangles are drawn with a pass-through vertex shader (``gl_Position`` is the
vertex attribute) and no depth test into a float colour target holding ``gl_PrimitiveID + 1``,
so every pixel shows the last triangle drawn over it, as :func:`glshade.reference.raster.
rasterize` gives it (the largest face index among a pixel's fragments).  The batches are
built to put pixel centres exactly on edges and one 1/256 px step beside them:

* ``random``: vertices anywhere in the view, random w (window positions with all 24 bits);
* ``ties``: window positions on the 1/512 px grid (w a power of two), so ``(x - 0.5) * 256``
  is often exactly halfway between two integers: the snapping's tie rule decides;
* ``centres``: vertices at pixel centres and one 1/256 step off them, so edges run exactly
  through centres (the fill rule decides) or one step beside them;
* ``mesh``: a jittered grid of quads split into two triangles each, random winding per
  triangle, vertices on the 1/256 grid: shared edges must be watertight and single-covered;
* ``clipped``: vertices out to +-1.6 in NDC and past near and far, so Mesa's clipper makes
  new vertices (the reference's :mod:`~glshade.reference.clipper`).

Both depth modes are drawn (reversed-Z changes the near plane and so the clipping).  For
each kind the script prints the pixels covered, the pixels the reference counted within
1/256 px of an edge (the band it used to mark ambiguous), coverage mismatches and pixels
where a different triangle shows.

Usage: ``python scripts/llvmpipe_coverage_probe.py [--batches N] [--seed S]``
"""
from __future__ import annotations

import argparse

import moderngl
import numpy as np

from glshade.gl.clip_control import set_zero_to_one
from glshade.gl.context import GLContext
from glshade.gl.target import RenderTarget
from glshade.reference import raster, zplane

VERT = "#version 330 core\nin vec4 in_clip;\nvoid main() { gl_Position = in_clip; }\n"
FRAG = ("#version 330 core\nout vec4 f;\n"
        "void main() { f = vec4(float(gl_PrimitiveID + 1), 0.0, 0.0, 1.0); }\n")
SIZES = ((64, 64), (61, 47))
KINDS = ("random", "ties", "centres", "mesh", "clipped")


def window_batch(kind: str, rng, size) -> tuple[np.ndarray, np.ndarray]:
    """(V, 2) window positions (float64, GL y up) and (F, 3) faces of one batch."""
    width, height = size
    scale = np.array([width, height], float)
    if kind == "random":
        return rng.uniform(-0.05, 1.05, (60, 2)) * scale, np.arange(60).reshape(20, 3)
    if kind == "ties":
        return (np.round(rng.uniform(0, 1, (60, 2)) * scale * 512) / 512,
                np.arange(60).reshape(20, 3))
    if kind == "centres":
        centre = rng.integers(0, scale, (60, 2)) + 0.5
        return centre + rng.integers(-1, 2, (60, 2)) / 256, np.arange(60).reshape(20, 3)
    if kind == "mesh":
        n = int(rng.integers(3, 9))
        g = np.stack(np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1)), -1)
        pts = g.reshape(-1, 2) * scale
        inner = ((pts > 0) & (pts < scale)).all(axis=1)
        jitter = rng.uniform(-0.3, 0.3, pts.shape) * scale / n
        pts[inner] += jitter[inner]
        pts = np.round(pts * 256) / 256 + rng.integers(0, 2, (1, 2)) / 512
        idx = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
        a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, :-1].ravel(), \
            idx[1:, 1:].ravel()
        diag = rng.random(len(a)) < 0.5
        t1 = np.where(diag[:, None], np.stack([a, b, d], 1), np.stack([a, b, c], 1))
        t2 = np.where(diag[:, None], np.stack([a, d, c], 1), np.stack([b, d, c], 1))
        faces = np.concatenate([t1, t2])
        flip = rng.random(len(faces)) < 0.5
        faces[flip] = faces[flip][:, [0, 2, 1]]
        return pts, faces[rng.permutation(len(faces))]
    if kind == "clipped":
        return rng.uniform(-0.3, 1.3, (60, 2)) * scale, np.arange(60).reshape(20, 3)
    raise ValueError(kind)


def clip_batch(kind: str, rng, size, reversed_z: bool):
    """(V, 4) float32 clip coordinates and (F, 3) faces of one batch of ``kind``."""
    win, faces = window_batch(kind, rng, size)
    ndc_xy = win / (np.array(size, float) / 2) - 1
    v = len(win)
    if kind == "clipped":
        z = rng.uniform(-0.3 if reversed_z else -1.3, 1.3, v)
    else:
        z = rng.uniform(0.0 if reversed_z else -1.0, 1.0, v)
    if kind in ("ties", "centres", "mesh"):
        w = 2.0 ** rng.integers(-1, 3, (v, 1))    # exact: positions stay on their grid
    else:
        w = rng.uniform(0.3, 5.0, (v, 1))
    clip = np.hstack([np.column_stack([ndc_xy, z]) * w, w]).astype(np.float32)
    return clip, faces


def draw_ids(ctx, prog, target, clip, faces, reversed_z: bool) -> np.ndarray:
    """(H, W) int: 1 + the last primitive drawn over each pixel (0: none); ``reversed_z``:
    with glClipControl's ZERO_TO_ONE (the near plane at z = 0), as glshade draws it."""
    data = np.ascontiguousarray(clip[faces.ravel()], np.float32)
    vbo = ctx.buffer(data.tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "4f", "in_clip")])
    target.begin((0, 0, 0))
    ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
    set_zero_to_one(reversed_z)
    try:
        vao.render(moderngl.TRIANGLES)
        ctx.finish()
    finally:
        set_zero_to_one(False)
    ids = target.read_color()[..., 0].astype(np.int64)
    vao.release()
    vbo.release()
    return ids


def reference_ids(clip, faces, size, depth):
    """(H, W) int like :func:`draw_ids`, from the reference rasterizer."""
    width, height = size
    f = raster.rasterize(clip.astype(np.float64), faces, size, "none", depth)
    ids = np.zeros(width * height, np.int64)
    np.maximum.at(ids, f.pixel, f.face + 1)
    return ids.reshape(height, width)


def edge_band(clip, faces, size, depth, snapper=zplane.snap) -> np.ndarray:
    """(H, W) bool: pixel centres within 1/256 px of an edge of a drawn (clipped) triangle,
    inside or out -- the band the reference used to mark ambiguous -- with vertices snapped
    by ``snapper``."""
    width, height = size
    _, win, _, _ = raster.clip_triangles(clip[faces].astype(np.float64), size,
                                         depth == "reversed")
    fixed = snapper(win).astype(np.float64)   # (T, 3, 2), centres at 256 i + 128
    py, px = np.mgrid[0:height, 0:width]
    cx, cy = px.ravel() * 256.0 + 128, py.ravel() * 256.0 + 128
    band = np.zeros(width * height, bool)
    for i in range(3):
        a, b = fixed[:, i], fixed[:, (i + 1) % 3]
        d = b - a
        length = np.hypot(d[:, 0], d[:, 1])
        t = ((cx[None] - a[:, :1]) * d[:, :1] + (cy[None] - a[:, 1:]) * d[:, 1:]) \
            / np.where(length == 0, 1, length ** 2)[:, None]
        t = np.clip(t, 0, 1)
        ex, ey = a[:, :1] + t * d[:, :1] - cx[None], a[:, 1:] + t * d[:, 1:] - cy[None]
        band |= (np.hypot(ex, ey) < 1.0).any(axis=0)
    return band.reshape(height, width)


def _snap_half_away(win):
    """The C fallback ``util_iround``: round half away from zero (not what x86 runs)."""
    f = (np.asarray(win)[..., :2].astype(np.float32) - np.float32(0.5)) * np.float32(256)
    return (np.sign(f) * np.floor(np.abs(f).astype(np.float64) + 0.5)).astype(np.int64) + 128


def _snap_unoffset(win):
    """Rounding ``x * 256`` (without the float32 half-pixel subtraction first)."""
    return np.rint(np.asarray(win)[..., :2].astype(np.float32) * np.float32(256)).astype(
        np.int64)


def _snap_trunc(win):
    """Truncation toward zero instead of rounding."""
    f = (np.asarray(win)[..., :2].astype(np.float32) - np.float32(0.5)) * np.float32(256)
    return np.trunc(f).astype(np.int64) + 128


#: alternative snapping rules, each run through the reference rasterizer in place of
#: zplane.snap: their coverage mismatches show what the probe can tell apart
ALTERNATIVES = {"round half away from zero": _snap_half_away,
                "x * 256 rounded (no float32 - 0.5)": _snap_unoffset,
                "truncation": _snap_trunc}


def alternative_mismatches(gl_ids, clip, faces, size, depth) -> dict[str, int]:
    """Coverage mismatches against GL of the reference with each of ALTERNATIVES."""
    out = {}
    exact = zplane.snap
    try:
        for name, snapper in ALTERNATIVES.items():
            zplane.snap = snapper
            ids = reference_ids(clip, faces, size, depth)
            out[name] = int(((gl_ids > 0) != (ids > 0)).sum())
    finally:
        zplane.snap = exact
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--batches", type=int, default=40, help="batches per kind, mode, size")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    total = {"covered": 0, "band": 0, "coverage": 0, "owner": 0}
    alt: dict[str, int] = {}
    with GLContext() as gl:
        ctx = gl.ctx
        print(ctx.info["GL_RENDERER"], ctx.info["GL_VERSION"])
        prog = ctx.program(vertex_shader=VERT, fragment_shader=FRAG)
        print(f"{'kind':8s} {'depth':9s} {'size':6s} {'tris':>6s} {'covered':>8s} "
              f"{'band':>7s} {'coverage':>9s} {'owner':>6s}")
        for reversed_z in (False, True):
            depth = "reversed" if reversed_z else "standard"
            for size in SIZES:
                target = RenderTarget(ctx, size, 1, "f4", depth)
                for kind in KINDS:
                    row = {"tris": 0, "covered": 0, "band": 0, "coverage": 0, "owner": 0}
                    for _ in range(args.batches):
                        clip, faces = clip_batch(kind, rng, size, reversed_z)
                        gl_ids = draw_ids(ctx, prog, target, clip, faces, reversed_z)
                        ref_ids = reference_ids(clip, faces, size, depth)
                        band = edge_band(clip, faces, size, depth)
                        row["tris"] += len(faces)
                        row["covered"] += int((gl_ids > 0).sum())
                        row["band"] += int(band.sum())
                        row["coverage"] += int(((gl_ids > 0) != (ref_ids > 0)).sum())
                        row["owner"] += int(((gl_ids > 0) & (ref_ids > 0)
                                             & (gl_ids != ref_ids)).sum())
                        for name, n in alternative_mismatches(gl_ids, clip, faces, size,
                                                              depth).items():
                            alt[name] = alt.get(name, 0) + n
                    for key in total:
                        total[key] += row[key]
                    print(f"{kind:8s} {depth:9s} {size[0]}x{size[1]:<3d} {row['tris']:6d} "
                          f"{row['covered']:8d} {row['band']:7d} {row['coverage']:9d} "
                          f"{row['owner']:6d}")
                target.release()
    print(f"total: {total['covered']} covered pixels, {total['band']} in the old 1/256 px "
          f"band; {total['coverage']} coverage mismatches, {total['owner']} pixels where "
          f"another triangle shows")
    print("coverage mismatches with another snapping rule:")
    for name, n in alt.items():
        print(f"  {n:8d}  {name}")


if __name__ == "__main__":
    main()

"""Measure how this machine's llvmpipe computes and stores window depth (docs/design.md).

Random triangles are drawn one at a time with a pass-through vertex shader (``gl_Position`` is
the vertex attribute, so the vertex stage does no arithmetic), into a 24-bit and a float32
depth buffer, and every covered pixel's stored depth is compared with candidate models of
llvmpipe's arithmetic (:mod:`glshade.reference.zplane` holds the one that matches; the plane
models assume the triangle is not clipped) and with what the reference rasterizer stores
(Mesa's clipper reproduced, :mod:`glshade.reference.clipper`; coverage counts too).  A model
that reproduces every stored value is printed with 0 mismatches.  ``--extent 1.6`` puts
vertices outside the view, so GL clips most triangles.

Usage: ``python scripts/llvmpipe_depth_probe.py [--triangles N] [--seed S]``
"""
from __future__ import annotations

import argparse

import numpy as np

from glshade.gl.clip_control import depth_test
from glshade.gl.context import GLContext
from glshade.gl.target import RenderTarget
from glshade.reference import raster, zplane

VERT = "#version 330 core\nin vec4 in_clip;\nvoid main() { gl_Position = in_clip; }\n"
FRAG = "#version 330 core\nout vec4 f;\nvoid main() { f = vec4(1.0); }\n"
VERT_MVP = ("#version 330 core\nuniform mat4 u_mvp;\nin vec3 in_position;\n"
            "void main() { gl_Position = u_mvp * vec4(in_position, 1.0); }\n")
SIZE = 64


def draw(ctx, prog, target, data, name, reversed_z):
    """Stored depth (H, W) float64 (24-bit units or float32 values) after one triangle."""
    vbo = ctx.buffer(np.ascontiguousarray(data, np.float32).tobytes())
    vao = ctx.vertex_array(prog, [(vbo, f"{data.shape[1]}f", name)])
    target.begin((0, 0, 0))
    with depth_test(ctx, reversed_z):
        vao.render()
    ctx.finish()
    z = target.read_depth().astype(np.float64)
    vao.release()
    vbo.release()
    return z if reversed_z else np.rint(z * float((1 << 24) - 1))


def models(win, reversed_z):
    """Candidate stored depths (H, W) of the triangle with float32 window coordinates
    ``win`` (3, 3): name -> array."""
    py, px = np.mgrid[0:SIZE, 0:SIZE]
    tri = win[None]
    out = {}
    for order in ("llvmpipe", "as-given"):
        for fused in (True, False):
            a0, dzdx, dzdy = zplane.plane(tri, order=order)
            z = zplane.interpolate(a0[0], dzdx[0], dzdy[0], px.ravel(), py.ravel(),
                                   fused=fused)
            name = f"order={order} fma={fused}"
            if reversed_z:
                out[name] = z.astype(np.float64)
            else:
                out[name + " round"] = zplane.unorm24(z)   # ties to even
                scaled = np.clip(z, 0, 1).astype(np.float32) * np.float32(16777215)
                out[name + " round-half-up"] = np.floor(scaled.astype(np.float64) + 0.5)
                out[name + " trunc"] = np.floor(np.clip(z, 0, 1).astype(np.float32)
                                                * np.float32(16777215)).astype(np.float64)
    lam = _barycentric(win.astype(np.float64), px.ravel() + 0.5, py.ravel() + 0.5)
    z64 = lam @ win[:, 2].astype(np.float64)
    out["float64 barycentric"] = (np.clip(z64, 0, 1).astype(np.float32).astype(np.float64)
                                  if reversed_z else np.rint(np.clip(z64, 0, 1) * 16777215.0))
    return {k: v.reshape(SIZE, SIZE) for k, v in out.items()}


def reference_stored(clip, reversed_z, clear):
    """(H, W) what glshade.reference.raster stores for one triangle (``clear`` where it
    covers nothing)."""
    depth = "reversed" if reversed_z else "standard"
    frags = raster.rasterize(clip.astype(np.float64), np.array([[0, 1, 2]]), (SIZE, SIZE),
                             "none", depth)
    out = np.full(SIZE * SIZE, clear)
    z = frags.z
    out[frags.pixel] = np.clip(z, 0, 1) if reversed_z else raster.depth_units(z)
    return out.reshape(SIZE, SIZE)


def _barycentric(w, px, py):
    x, y = w[:, 0], w[:, 1]
    area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0])
    lam = np.empty((len(px), 3))
    for i in range(3):
        j, k = (i + 1) % 3, (i + 2) % 3
        lam[:, i] = (x[k] - x[j]) * (py - y[j]) - (y[k] - y[j]) * (px - x[j])
    return lam / area


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--triangles", type=int, default=300)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--extent", type=float, default=1.0,
                        help="vertices within +-EXTENT in NDC x and y (beyond 1: clipped)")
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    with GLContext() as gl:
        ctx = gl.ctx
        print(ctx.info["GL_RENDERER"], ctx.info["GL_VERSION"])
        prog = ctx.program(vertex_shader=VERT, fragment_shader=FRAG)
        prog_mvp = ctx.program(vertex_shader=VERT_MVP, fragment_shader=FRAG)
        for reversed_z in (False, True):
            target = RenderTarget(ctx, (SIZE, SIZE), 1, "f4",
                                  "reversed" if reversed_z else "standard")
            clear = 0.0 if reversed_z else float((1 << 24) - 1)
            mism: dict[str, int] = {}
            vmism: dict[str, int] = {}
            pixels = 0
            for _ in range(args.triangles):
                # window-space triangle, at random depths and w; clip = ndc * w
                ndc = rng.uniform(-args.extent, args.extent, (3, 3))
                e = args.extent   # beyond 1: past the near and far planes too
                ndc[:, 2] = rng.uniform(1.0 - e if reversed_z else -e, e, 3)
                if rng.random() < 0.3:   # nearly coincident depths: the ties that matter
                    ndc[:, 2] = ndc[0, 2] + rng.normal(0, 1e-5, 3)
                w = rng.uniform(0.3, 5.0, (3, 1))
                clip = np.hstack([ndc * w, w]).astype(np.float32)
                stored = draw(ctx, prog, target, clip, "in_clip", reversed_z)
                covered = stored != clear
                pixels += int(covered.sum())
                win = zplane.window_from_clip(clip.astype(np.float64)[None], SIZE, SIZE,
                                              reversed_z)[0]
                for name, z in models(win, reversed_z).items():
                    mism[name] = mism.get(name, 0) + int((z[covered] != stored[covered]).sum())
                # the reference rasterizer: Mesa's clipper reproduced too (coverage as well)
                ref = reference_stored(clip, reversed_z, clear)
                name = "glshade.reference.raster (clipper too; + coverage mismatches)"
                mism[name] = mism.get(name, 0) + int((ref != stored).sum())
                # the same through a u_mvp vertex stage (glshade's mesh.vert arithmetic)
                mvp = np.eye(4) + rng.normal(0, 0.3, (4, 4))
                mvp[3] = [0.05, -0.03, 0.4, 2.0] + rng.normal(0, 0.02, 4)
                pos = rng.uniform(-1, 1, (3, 3)).astype(np.float32)
                c64 = np.hstack([pos, np.ones((3, 1))]) @ mvp.T
                ndc64 = c64[:, :3] / c64[:, 3:]
                if (np.abs(ndc64).max() > args.extent or (c64[:, 3] <= 0).any()
                        or (reversed_z and ndc64[:, 2].min() < 0)):   # only unclipped ones
                    continue
                prog_mvp["u_mvp"].write(mvp.astype(np.float32).T.tobytes())
                stored = draw(ctx, prog_mvp, target, pos, "in_position", reversed_z)
                covered = stored != clear
                for name, fused in (("fma chain", True), ("mul-add chain", False),
                                    ("float64 then round", None)):
                    c = (c64.astype(np.float32) if fused is None else
                         zplane.clip_from_local(pos.astype(np.float64), mvp, fused=fused))
                    win = zplane.window_from_clip(c[None], SIZE, SIZE, reversed_z)[0]
                    z = models(win, reversed_z)["order=llvmpipe fma=True" +
                                                ("" if reversed_z else " round")]
                    vmism[name] = vmism.get(name, 0) + int((z[covered] != stored[covered]).sum())
            mode = "reversed-Z float32" if reversed_z else "24-bit unorm"
            print(f"\n{mode}: {args.triangles} triangles, {pixels} covered pixels; mismatches:")
            for name, n in sorted(mism.items(), key=lambda kv: kv[1]):
                print(f"  {n:8d}  {name}")
            print("  vertex stage u_mvp * vec4(p, 1):")
            for name, n in vmism.items():
                print(f"  {n:8d}  {name}")
            target.release()


if __name__ == "__main__":
    main()

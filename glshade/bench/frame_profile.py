"""Where an 8-bit frame's time goes against raw moderngl, in one process, interleaved.

    python -m glshade.bench.frame_profile [--quick] [--frames 40] [-o FILE]

Per size and icosphere (1,280 and 20,480 triangles, one attenuated point light), five
workloads take turns frame by frame, so the machine's noise hits them alike:

* ``raw``: :class:`glshade.bench.raw.RawPhong` -- its own trivial Phong shader, RGBA8, back-face
  culling, clear + draw + readback;
* ``glshade's program``: the same clear, draw and readback, issued by hand, but with the very
  program, uniforms and vertex arrays glshade's renderer prepared for the scene (no
  :meth:`Renderer.render` around it: no plan lookup, occlusion query, ``glFinish`` or Frame);
* ``glshade 8-bit``: ``render(scene, dtype="uint8")``;
* ``+ depth``: the same with ``depth=True`` (the depth readback; conversion waits for use);
* ``sRGB``: ``dtype="uint8", srgb=True`` (GL's sRGB encode on write).

Then the first frame of a fresh process against raw moderngl's
(:mod:`glshade.bench.first_frame`).

The ratios split glshade's frame / raw into the lighting program's own cost (glshade's program
/ raw: the GLSL twin of glshade.lighting with its NaN guards, against a shader that has none)
and glshade's overhead around the draw (glshade 8-bit / glshade's program).  Wall-clock
medians; the load average is printed with them.
"""
from __future__ import annotations

import argparse
import os
import statistics
import time
from collections.abc import Callable
from functools import partial

import numpy as np

LEVELS = {3: 1280, 5: 20480}
WORKLOADS = ("raw", "glshade's program", "glshade 8-bit", "+ depth", "sRGB")


class GlshadeProgramDraw:
    """Clear + draw + 8-bit readback of the draws ``renderer`` prepared for ``scene`` (its
    programs, uniforms, light block and vertex arrays), issued directly; ``srgb``: into the
    sRGB target, GL encoding on write."""

    def __init__(self, renderer, scene, srgb: bool = False):
        renderer.render(scene, dtype="uint8", srgb=srgb)   # plan and prepare, as a first frame
        self.renderer, self.scene = renderer, scene
        with renderer.lock, renderer.ctx:
            self.target = renderer._target("srgb8" if srgb else "u1")
        self.prepared = renderer._last.prepared

    def frame(self) -> np.ndarray:
        """(H, W, 4) uint8 RGBA, row 0 = top (glshade's flipped framebuffer)."""
        from glshade.gl import clip_control

        r = self.renderer
        with r.lock, r.ctx as ctx:
            self.target.begin(self.scene.background)
            ctx.front_face = "cw"
            with clip_control.depth_test(ctx, False):
                r._draw_meshes(self.prepared)
            self.target.finish()
            return self.target.read_color()


def interleaved(workloads: dict[str, Callable[[], object]], frames: int) -> dict[str, float]:
    """Median wall ms of each workload, run in turn ``frames`` times (after one untimed
    round)."""
    times: dict[str, list[float]] = {k: [] for k in workloads}
    for fn in workloads.values():
        fn()
    for _ in range(frames):
        for name, fn in workloads.items():
            t = time.perf_counter()
            fn()
            times[name].append(1e3 * (time.perf_counter() - t))
    return {k: statistics.median(v) for k, v in times.items()}


def profile(sizes=(512, 1024), levels=(3, 5), frames: int = 40) -> list[dict]:
    """One row per (size, triangles): median ms of each of :data:`WORKLOADS` and the ratios
    ``total`` (glshade 8-bit / raw), ``lighting`` (glshade's program / raw), ``own``
    (glshade 8-bit / glshade's program), ``depth`` (+ depth / glshade 8-bit), ``srgb``
    (sRGB / glshade 8-bit); ``same_image``: glshade's program drew glshade's frame."""
    from glshade.bench.raw import RawPhong
    from glshade.bench.speed import sphere_scene
    from glshade.gl.renderer import Renderer

    rows = []
    for size in sizes:
        with Renderer(size=(size, size)) as r:
            for level in levels:
                scene = sphere_scene(level)
                with r.lock, r.ctx as ctx:
                    raw = RawPhong(ctx, scene, (size, size), dtype="f1")
                by_hand = GlshadeProgramDraw(r, scene)
                same = bool(np.array_equal(by_hand.frame()[..., :3],
                                           r.render(scene, dtype="uint8").color))

                def raw_frame(raw=raw):
                    with r.lock, r.ctx:
                        raw.frame()

                def glshade(scene=scene, **kw) -> None:
                    r.render(scene, dtype="uint8", **kw)

                ms = interleaved({
                    "raw": raw_frame, "glshade's program": by_hand.frame,
                    "glshade 8-bit": glshade, "+ depth": partial(glshade, depth=True),
                    "sRGB": partial(glshade, srgb=True)}, frames)
                with r.lock, r.ctx:
                    raw.release()
                rows.append({"size": size, "triangles": LEVELS[level], "ms": ms,
                             "total": ms["glshade 8-bit"] / ms["raw"],
                             "lighting": ms["glshade's program"] / ms["raw"],
                             "own": ms["glshade 8-bit"] / ms["glshade's program"],
                             "depth": ms["+ depth"] / ms["glshade 8-bit"],
                             "srgb": ms["sRGB"] / ms["glshade 8-bit"], "same_image": same})
    return rows


def report_lines(rows: list[dict], frames: int) -> list[str]:
    """The Markdown section of the frame profile."""
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    out = ["## The 8-bit frame against raw moderngl, in one process", "",
           f"Median wall ms of {frames} frames per workload, taking turns frame by frame "
           f"(`python -m glshade.bench.frame_profile`); load average {load} "
           f"({os.cpu_count()} CPUs).", "",
           "| size | triangles | " + " | ".join(f"{w} ms" for w in WORKLOADS)
           + " | glshade / raw (≤ 1.10) | program / raw | glshade / program "
             "| depth / colour (≤ 1.15) | sRGB / linear | same image |",
           "|---:|---:|" + "---:|" * (len(WORKLOADS) + 5) + "---|"]
    for r in rows:
        out.append(f"| {r['size']}² | {r['triangles']:,} | "
                   + " | ".join(f"{r['ms'][w]:.2f}" for w in WORKLOADS)
                   + f" | {r['total']:.2f} | {r['lighting']:.2f} | {r['own']:.2f} | "
                     f"{r['depth']:.2f} | {r['srgb']:.2f} | {'yes' if r['same_image'] else 'NO'} |")
    out += ["", "program / raw: glshade's lighting program (NaN-guarded normalisations, the "
            "attenuation and specular terms of shaders/lighting.glsl) drawn by hand against "
            "raw's shader; glshade / program: everything glshade adds around that draw (plan "
            "lookup, uniforms, occlusion query, glFinish, Frame).", ""]
    return out


def first_frame_lines(quick: bool = False, runs: int = 5) -> list[str]:
    """The section of :mod:`glshade.bench.first_frame`: a fresh process's Mesh + first frame
    of 327,680 triangles at 512² against raw moderngl's (quick: 20,480 at 256², 2 runs)."""
    from glshade.bench import first_frame

    result = first_frame.measure(5, 256, 2) if quick else first_frame.measure(7, 512, runs)
    return first_frame.report_lines(result)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m glshade.bench.frame_profile",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="256² only, few frames")
    ap.add_argument("--frames", type=int, default=40, help="frames per median")
    ap.add_argument("-o", "--output", help="also write the Markdown here")
    args = ap.parse_args(argv)
    frames = 6 if args.quick else args.frames
    rows = profile((256,) if args.quick else (512, 1024), (3, 5), frames)
    text = "\n".join(report_lines(rows, frames) + first_frame_lines(args.quick))
    print(text)
    if args.output:
        with open(args.output, "w") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""``python -m glshade.bench.adaptive``: shading="adaptive" against pure Gouraud and pure Phong.

Per scene (icosphere, point lights, ns 32, 512^2): the split (triangles vertex-lit /
fragment-lit), warm frame medians of the three shadings -- one renderer each, so each keeps
its cached plan as a repeated frame does, interleaved frame by frame so the machine's noise
hits all three alike -- their ratios, the cost of classifying the triangles once (uncached:
paid on the first frame and whenever the scene or the camera changes), and the largest
|adaptive - Phong| and |Gouraud - Phong| in float levels.  The 1-minute load average is
printed with the table: compare ratios within one run.
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from contextlib import ExitStack
from pathlib import Path

import numpy as np

from glshade.bench.speed import sphere_scene
from glshade.gl.renderer import Renderer
from glshade.model.lights import PointLight
from glshade.plan.adaptive import error_bound
from glshade.plan.draws import plan_draws
from glshade.plan.options import RenderOptions

SHADINGS = ("gouraud", "phong", "adaptive")


def point_lights(n: int) -> list:
    """n attenuated point lights in front of the sphere, total intensity 1."""
    rng = np.random.default_rng(n)
    return [PointLight(position=tuple(rng.uniform(-3, 3, 2)) + (3.0,), intensity=1.0 / n,
                       attenuation=(1, 0.05, 0.01)) for _ in range(n)]


def classification_ms(scene, size) -> float:
    """Milliseconds to bound every triangle of every mesh once (no cache)."""
    draws = plan_draws(scene, size, RenderOptions(shading="gouraud")).draws
    t = time.perf_counter()
    for draw in draws:
        error_bound(draw)
    return 1e3 * (time.perf_counter() - t)


def measure(renderers, scene, frames: int) -> dict:
    """One row: split, medians per shading, ratios, classification cost, errors vs Phong."""
    out = {s: r.render(scene, s) for s, r in renderers.items()}      # warm: plan, compile
    times: dict[str, list[float]] = {s: [] for s in renderers}
    for _ in range(frames):
        for s, r in renderers.items():
            t = time.perf_counter()
            r.render(scene, s)
            times[s].append(1e3 * (time.perf_counter() - t))
    ms = {s: statistics.median(v) for s, v in times.items()}
    phong = out["phong"].color
    vertex, fragment = out["adaptive"].split[0]
    return {"triangles": vertex + fragment, "lights": len(scene.lights), "vertex": vertex,
            "fragment": fragment, **{f"{s}_ms": ms[s] for s in SHADINGS},
            "adaptive_per_gouraud": ms["adaptive"] / ms["gouraud"],
            "phong_per_adaptive": ms["phong"] / ms["adaptive"],
            "classify_ms": classification_ms(scene, next(iter(renderers.values())).size),
            "adaptive_err": 255 * float(np.abs(out["adaptive"].color - phong).max()),
            "gouraud_err": 255 * float(np.abs(out["gouraud"].color - phong).max())}


def run(levels=(5, 6), light_counts=(1, 4, 8, 16), size: int = 512, frames: int = 15) -> list:
    rows = []
    with ExitStack() as stack:
        renderers = {s: stack.enter_context(Renderer(size=(size, size))) for s in SHADINGS}
        for level in levels:
            for n in light_counts:
                rows.append(measure(renderers, sphere_scene(level, lights=point_lights(n)),
                                    frames))
    return rows


def markdown(rows, size: int, load: tuple) -> str:
    lines = [f"{size}×{size} pixels; 1-minute load average {load[0]:.1f} at the start, "
             f"{load[1]:.1f} at the end (2 cores, shared).", "",
             "| triangles | lights | vertex-lit / fragment-lit | Gouraud ms | Phong ms | "
             "adaptive ms | adaptive / Gouraud | Phong / adaptive | classification ms (once) "
             "| max \\|adaptive − Phong\\| (levels) | max \\|Gouraud − Phong\\| |",
             "|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {r['triangles']:,} | {r['lights']} | {r['vertex']:,} / "
                     f"{r['fragment']:,} | {r['gouraud_ms']:.1f} | {r['phong_ms']:.1f} | "
                     f"{r['adaptive_ms']:.1f} | {r['adaptive_per_gouraud']:.2f}× | "
                     f"{r['phong_per_adaptive']:.2f}× | {r['classify_ms']:.0f} | "
                     f"{r['adaptive_err']:.2f} | {r['gouraud_err']:.2f} |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m glshade.bench.adaptive", description=__doc__)
    ap.add_argument("--quick", action="store_true", help="icosphere 5 only, 1 and 4 lights")
    ap.add_argument("-o", "--output", type=Path, help="also write the table here (markdown)")
    args = ap.parse_args(argv)
    start = os.getloadavg()[0]
    rows = run((5,), (1, 4), frames=5) if args.quick else run()
    text = markdown(rows, 512, (start, os.getloadavg()[0]))
    print(text, end="")
    if args.output:
        from glshade.frame import atomic_write
        atomic_write(args.output, lambda f: f.write(text.encode()))
    return 0


if __name__ == "__main__":
    sys.exit(main())

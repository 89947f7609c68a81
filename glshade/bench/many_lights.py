"""Many ranged lights, naive against tiled light lists.

``glshade bench many-lights`` (``python -m glshade.bench.many_lights``): a 40 x 40 floor and
36 spheres under 1 ... 1024 ranged point lights; per size and shading, the frame time with
``light_lists="all"`` (every light that reaches a mesh, at every pixel) and ``"tiled"`` (each
tile's list), medians of warm frames, interleaved, and each one's ratio to its 1-light frame.
"""
from __future__ import annotations

import os
import statistics
import time

import numpy as np

from glshade.io.argparser import Parser
from glshade.model.camera import Camera
from glshade.model.lights import PointLight
from glshade.model.material import Material
from glshade.model.primitives import icosphere, plane
from glshade.model.scene import Scene
from glshade.plan.transforms import translation
from glshade.typing import ShadingChoice

LIGHT_COUNTS = (1, 4, 16, 64, 256, 1024)
FLOOR = 40.0       # floor edge, world units
LIGHT_RANGE = 3.0  # every light's range


def many_light_scene(n_lights: int, seed: int = 0, light_range: float = LIGHT_RANGE,
                     spheres: int = 6, subdivisions: int = 2) -> Scene:
    """The benchmark scene: a FLOOR-sized floor (z = 0) with spheres x spheres spheres on it,
    under ``n_lights`` point lights of range ``light_range`` at 0.5 - 2 above the floor,
    scattered uniformly (seeded) over it, seen from above at about 35 degrees."""
    rng = np.random.default_rng(seed)
    floor = plane(FLOOR, 16, Material(ambient=0.05, diffuse=0.7, specular=0.3, shininess=32),
                  name="floor")
    step = FLOOR / spheres
    centres = (np.arange(spheres) - (spheres - 1) / 2) * step
    balls = [icosphere(subdivisions, 0.9, Material(ambient=0.05, diffuse=0.6, specular=0.4,
                                                   shininess=48),
                       model_matrix=translation((x, y, 0.9)), name=f"sphere{i}")
             for i, (x, y) in enumerate((x, y) for x in centres for y in centres)]
    xy = rng.uniform(-FLOOR / 2, FLOOR / 2, (n_lights, 2))
    z = rng.uniform(0.5, 2.0, n_lights)
    colour = rng.uniform(0.3, 1.0, (n_lights, 3))
    lights = [PointLight(position=(float(x), float(y), float(h)), intensity=tuple(map(float, c)),
                         range=light_range) for (x, y), h, c in zip(xy, z, colour, strict=True)]
    camera = Camera(eye=(0.0, -30.0, 24.0), target=(0.0, -2.0, 0.0), up=(0.0, 0.0, 1.0),
                    fov_y=50.0, near=1.0, far=120.0)
    return Scene(meshes=[floor] + balls, lights=lights, camera=camera, ambient=(1.0,) * 3)


def time_frames(renderers: dict, scene, shading: ShadingChoice, frames: int,
                budget_s: float = 20.0) -> dict:
    """Median ms of ``scene`` per ``light_lists`` mode, one renderer each ({mode: Renderer},
    so each keeps its cached plan as a repeated frame does), frames interleaved mode by mode
    after one warm-up frame each (which compiles, plans and bins); at least 2 frames each,
    fewer than ``frames`` once ``budget_s`` is spent."""
    times: dict[str, list[float]] = {mode: [] for mode in renderers}
    for mode, renderer in renderers.items():
        renderer.render(scene, shading, light_lists=mode)
    start = time.perf_counter()
    for i in range(frames):
        for mode, renderer in renderers.items():
            t0 = time.perf_counter()
            renderer.render(scene, shading, light_lists=mode)
            times[mode].append(1e3 * (time.perf_counter() - t0))
        if i >= 1 and time.perf_counter() - start > budget_s:
            break
    return {mode: statistics.median(t) for mode, t in times.items()}


def list_stats(renderer, scene, shading: ShadingChoice) -> tuple[float, int, float]:
    """(mean list length over the tiles the floor covers, max, ms to plan and bin once)."""
    from glshade.plan.draws import plan_draws
    from glshade.plan.options import RenderOptions

    t0 = time.perf_counter()
    plan = plan_draws(scene, renderer.size,
                      RenderOptions(shading=shading, light_lists="tiled"))
    ms = 1e3 * (time.perf_counter() - t0)
    floor = [s for s in plan.light_lists if s.draw == 0]
    return (floor[0].mean, floor[0].max, ms) if floor else (0.0, 0, ms)


def sweep(sizes=(512, 1024), counts=LIGHT_COUNTS, shadings=("phong", "gouraud"),
          frames: int = 7, light_range: float = LIGHT_RANGE) -> list[dict]:
    """One row per (size, shading, light count): ms with light_lists "all" and "tiled", their
    ratios to the first count's (1 light) frame with "all" (today's frame), and the floor's
    list statistics."""
    from glshade.gl.renderer import Renderer

    rows = []
    for size in sizes:
        with Renderer(size=(size, size)) as naive, Renderer(size=(size, size)) as tiled:
            for shading in shadings:
                base = None
                for n in counts:
                    scene = many_light_scene(n, light_range=light_range)
                    ms = time_frames({"all": naive, "tiled": tiled}, scene, shading, frames)
                    base = base or ms
                    mean, most, bin_ms = list_stats(tiled, scene, shading)
                    rows.append({"size": size, "shading": shading, "lights": n,
                                 "all_ms": ms["all"], "tiled_ms": ms["tiled"],
                                 "all_ratio": ms["all"] / base["all"],
                                 "tiled_ratio": ms["tiled"] / base["all"],
                                 "list_mean": mean, "list_max": most, "plan_ms": bin_ms})
    return rows


def loop_cost(size: int = 512, counts=(1, 16, 64), frames: int = 7) -> list[dict]:
    """The two light loops at the same light count: every light reaching every pixel (range
    1000), summed by the compile-time loop ("all") or read from the tile lists ("tiled": an
    index texelFetch and a run-time bound per light); rows (lights, all_ms, tiled_ms) and
    the per-light slopes over the counts."""
    from glshade.gl.renderer import Renderer

    rows = []
    with Renderer(size=(size, size)) as naive, Renderer(size=(size, size)) as tiled:
        for n in counts:
            scene = many_light_scene(n, light_range=1000.0)
            ms = time_frames({"all": naive, "tiled": tiled}, scene, "phong", frames)
            rows.append({"size": size, "lights": n, "all_ms": ms["all"], "tiled_ms": ms["tiled"]})
    span = rows[-1]["lights"] - rows[0]["lights"]
    for mode in ("all", "tiled"):
        slope = (rows[-1][f"{mode}_ms"] - rows[0][f"{mode}_ms"]) / max(span, 1)
        for r in rows:
            r[f"{mode}_ms_per_light"] = slope
    return rows


def loop_table(rows: list[dict]) -> str:
    lines = ["| size | lights (all reach every pixel) | compile-time loop ms | tile-list loop ms "
             "| list / compile-time |", "|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {r['size']}² | {r['lights']} | {r['all_ms']:.1f} | {r['tiled_ms']:.1f} "
                     f"| {r['tiled_ms'] / r['all_ms']:.2f}× |")
    r = rows[-1]
    lines.append(f"\nPer light (slope {rows[0]['lights']} → {r['lights']}): compile-time loop "
                 f"{r['all_ms_per_light']:.2f} ms, tile-list loop {r['tiled_ms_per_light']:.2f} "
                 f"ms ({r['tiled_ms_per_light'] / r['all_ms_per_light']:.2f}×).")
    return "\n".join(lines)


COLUMNS = ("| size | shading | lights | all ms | tiled ms | all / 1 light | tiled / 1 light "
           "| all / tiled | floor list mean | max | plan + bin ms (once) |\n"
           "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")


def table(rows: list[dict]) -> str:
    """The sweep as a Markdown table."""
    lines = [COLUMNS]
    for r in rows:
        lines.append(f"| {r['size']}² | {r['shading']} | {r['lights']} | {r['all_ms']:.1f} | "
                     f"{r['tiled_ms']:.1f} | {r['all_ratio']:.2f}× | {r['tiled_ratio']:.2f}× | "
                     f"{r['all_ms'] / r['tiled_ms']:.2f}× | {r['list_mean']:.1f} | "
                     f"{r['list_max']} | {r['plan_ms']:.0f} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = Parser(prog="glshade bench many-lights", description=__doc__)
    parser.add_argument("--sizes", type=int, nargs="+", default=[512, 1024])
    parser.add_argument("--lights", type=int, nargs="+", default=list(LIGHT_COUNTS))
    parser.add_argument("--shadings", nargs="+", default=["phong", "gouraud"],
                        choices=["phong", "gouraud", "adaptive"])
    parser.add_argument("--frames", type=int, default=7)
    parser.add_argument("--range", type=float, default=LIGHT_RANGE, dest="light_range")
    parser.add_argument("--loops", action="store_true",
                        help="also time the two light loops with every light at every pixel")
    parser.add_argument("-o", "--output", help="also write the table to this Markdown file")
    args = parser.parse_args(argv)
    load = os.getloadavg()[0]
    rows = sweep(args.sizes, args.lights, args.shadings, args.frames, args.light_range)
    text = (f"1-minute load average {load:.1f} at the start, {os.getloadavg()[0]:.1f} at the "
            f"end of the sweep ({os.cpu_count()} cores); range {args.light_range:g}, medians "
            f"of up to {args.frames} warm frames, all / tiled interleaved.\n\n" + table(rows))
    if args.loops:
        text += "\n\n" + loop_table(loop_cost(args.sizes[0], frames=args.frames)) + \
            f"\n\nLoad average {os.getloadavg()[0]:.1f} after the loop rows."
    print(text)
    if args.output:
        from pathlib import Path

        from glshade.frame import atomic_write

        atomic_write(Path(args.output), lambda f: f.write((text + "\n").encode()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

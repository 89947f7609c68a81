"""The speed report of ``python -m glshade.bench``: Markdown, JSON and CSV (see
:mod:`glshade.bench.writer`) and an optional plot."""
from __future__ import annotations

import math

from glshade.bench import speed as bench
from glshade.bench.writer import Report, machine_header
from glshade.frame import pil_png
from glshade.io.argparser import Parser


def _growth(points) -> str:
    """Log-log slope between the first and last point: 1 = linear, 0 = flat."""
    (x0, y0), (x1, y1) = points[0], points[-1]
    return f"{math.log(y1 / y0) / math.log(x1 / x0):.2f}"


def _plot(scaling: dict, output: str):
    """Log-log cost curves next to the Markdown report; None without matplotlib."""
    from pathlib import Path

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
    for ax, (name, label) in zip(axes, (("triangles", "triangles (512², 1 light)"),
                                        ("pixels", "pixels (20,480 triangles)"),
                                        ("lights", "point lights (512², 20,480 tri)")),
                                 strict=False):
        x, y = zip(*scaling[name], strict=True)
        ax.loglog(x, y, "o-")
        ax.set_xlabel(label)
        ax.set_ylabel("ms per frame")
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    path = Path(output).with_name("speed_scaling.png")
    fig.savefig(path, dpi=90, pil_kwargs={"pnginfo": pil_png(True)["pnginfo"]})
    plt.close(fig)
    return path


def report(args) -> Report:
    """Run every section and collect it (``Report.markdown()``, ``.json()``, ``.csv()``)."""
    levels = [5] if args.quick else [5, 7]
    sizes = [512] if args.quick else [512, 1024]
    frames = 8 if args.quick else args.frames
    header = machine_header()
    rep = Report(f"glshade speed ({header['gl_renderer']})", header)
    rep.text("Wall-clock ms of warm frames: median (min–max, n = frames timed); A/B columns "
             "interleaved frame by frame. The same numbers are in the .json and .csv beside "
             "this file.", "")
    ff = bench.first_frame(512)
    rep.text("## First frame (512², 20,480 triangles)", "")
    rep.table("first frame", [ff], [("context ms", "context_ms", ".1f"),
                                    ("compile + upload ms", "compile_upload_ms", ".1f"),
                                    ("steady ms", "steady_ms", ".2f")])
    rep.text("## glshade vs raw moderngl (same draw, same RGBA32F readback)", "")
    rep.table("glshade vs raw moderngl", bench.versus_raw(levels, sizes, frames),
              [("size", "size", lambda v: f"{v}²"), ("triangles", "triangles", ""),
               ("glshade ms", "glshade_ms", ".2f"), ("raw moderngl ms", "raw_ms", ".2f"),
               ("ratio", "ratio", ".3f"),
               ("image vs raw, max levels", "max_levels_vs_raw", "")])
    rep.text("## Specialised vs general program", "")
    rep.table("specialised vs general", bench.specialised_vs_general(levels, sizes, frames),
              [("scene", "case", ""), ("size", "size", lambda v: f"{v}²"),
               ("triangles", "triangles", ""), ("specialised ms", "specialised_ms", ".2f"),
               ("general ms", "general_ms", ".2f"),
               ("general / specialised", "speedup", ".2f")])
    _scaling(rep, args, frames)
    _reversed_z(rep, levels, sizes, frames)
    ref = bench.reference_cost([3, 5] if args.quick else [3, 5, 6], 256)
    rep.text("## The oracle's price: NumPy reference vs GL, 256², Phong", "")
    rep.table("reference vs GL", ref, [("triangles", "triangles", ""), ("GL ms", "gl_ms", ".2f"),
                                       ("reference ms", "reference_ms", ".0f"),
                                       ("reference / GL", "ratio", lambda v: f"{v:.0f}×")])
    from glshade.bench import vertex_cache

    orders = sum((vertex_cache.measure(5 if args.quick else 7, size, 2 if args.quick else 6,
                                       3 if args.quick else 10)
                  for size in ([256] if args.quick else [512, 1024])), [])
    rep.text("", *vertex_cache.lines(orders))
    rep.data("vertex cache", [vertex_cache.record(r) for r in orders])
    from glshade.bench import frame_profile

    profile_frames = 6 if args.quick else 40
    prof = frame_profile.profile([256] if args.quick else [512, 1024], [3, 5], profile_frames)
    rep.text("", *frame_profile.report_lines(prof, profile_frames))
    rep.text("", *frame_profile.first_frame_lines(args.quick))
    rep.data("frame profile", [{**{k: v for k, v in r.items() if k != "ms"},
                                **{f"{w} ms": r["ms"][w] for w in frame_profile.WORKLOADS}}
                               for r in prof])
    from glshade.bench import textures

    speed = sum((textures.measure_speed(size, 2 if args.quick else 5, 3 if args.quick else 10,
                                        4 if args.quick else 6)
                 for size in ([256] if args.quick else [512, 1024])), [])
    accuracy = textures.measure_accuracy(64 if args.quick else 128)
    rep.text("", *textures.lines(speed, accuracy))
    rep.data("texture speed", [{k: float(v) if k == "ms" else v for k, v in r.items()
                                if k != "rounds"} for r in speed])
    rep.data("texture accuracy", accuracy)
    from glshade.bench import peers

    rows, skipped = peers.measure([3, 5] if args.quick else [3, 5, 7],
                                  [256] if args.quick else [512, 1024], frames)
    rep.text("", *peers.report_lines(rows, skipped))     # the Markdown in its own layout
    rep.data("peers", rows)
    rep.data("peers skipped", [{"system": k, "reason": v} for k, v in skipped.items()])
    return rep


def _reversed_z(rep: Report, levels, sizes, frames: int) -> None:
    rep.text("## Reversed-Z vs standard depth (float32 depth + glClipControl vs 24-bit)", "",
             "Same scene and camera but `Camera(depth=...)`; `depth=True` columns include "
             "reading the depth buffer and converting it to eye depth (`frame.depth`).", "")
    rep.table("reversed-Z vs standard depth", bench.reversed_z_cost(levels, sizes, frames),
              [("size", "size", lambda v: f"{v}²"), ("triangles", "triangles", ""),
               ("standard ms", "standard_ms", ".2f"), ("reversed-Z ms", "reversed_ms", ".2f"),
               ("reversed / standard", "ratio", ".3f"),
               ("standard, depth=True ms", "standard_depth_ms", ".2f"),
               ("reversed-Z, depth=True ms", "reversed_depth_ms", ".2f"),
               ("ratio, depth=True", "depth_ratio", ".3f"),
               ("image vs standard, max levels", "max_levels", "")])


def _scaling(rep: Report, args, frames: int) -> None:
    sc = bench.scaling([3, 5, 6] if args.quick else [3, 5, 6, 7, 8],
                       [256, 512] if args.quick else [256, 512, 1024, 2048],
                       [1, 16] if args.quick else [1, 4, 16, 64, 256], frames)
    rep.text("## Cost vs triangles, pixels, lights (Phong)", "")
    for name, unit in (("triangles", "512², 1 light"), ("pixels", "20,480 triangles"),
                       ("lights", "512², 20,480 triangles")):
        pts = sc[name]
        rep.text(f"{name} ({unit}): log-log slope {_growth(pts)}", "")
        rep.table(f"cost vs {name}", [{"x": x, "ms": y} for x, y in pts],
                  [(name, "x", ","), ("ms", "ms", ".2f")])
    if args.output:
        plot = _plot(sc, args.output)
        rep.text(f"![cost vs triangles, pixels and lights]({plot.name})" if plot else
                 "(install matplotlib for the scaling plot)", "")


def main(argv=None) -> int:
    ap = Parser(prog="glshade bench speed", description=bench.__doc__)
    ap.add_argument("--quick", action="store_true", help="small sweeps (about a minute)")
    ap.add_argument("--frames", type=int, default=30, help="frames per median")
    ap.add_argument("-o", "--output", help="also write the Markdown report here, with the "
                                           "same numbers as NAME.json and NAME.csv beside it")
    args = ap.parse_args(argv)
    if args.output:
        from pathlib import Path

        Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    rep = report(args)
    print(rep.markdown(), end="")
    if args.output:
        written = rep.write(args.output)
        print(f"-> {', '.join(map(str, written))}")
    return 0

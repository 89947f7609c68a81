"""Markdown (and an optional plot) for ``python -m glshade.bench``."""
from __future__ import annotations

import argparse
import math

from glshade.bench import speed as bench
from glshade.frame import pil_png


def _growth(points) -> str:
    """Log-log slope between the first and last point: 1 = linear, 0 = flat."""
    (x0, y0), (x1, y1) = points[0], points[-1]
    return f"{math.log(y1 / y0) / math.log(x1 / x0):.2f}"


def _table(rows, columns) -> list[str]:
    head = "| " + " | ".join(c for c, _ in columns) + " |"
    rule = "|" + "|".join("---:" for _ in columns) + "|"
    body = ["| " + " | ".join(fmt(r) for _, fmt in columns) + " |" for r in rows]
    return [head, rule, *body]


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
                                        ("lights", "point lights (512², 20,480 tri)"))):
        x, y = zip(*scaling[name])
        ax.loglog(x, y, "o-")
        ax.set_xlabel(label)
        ax.set_ylabel("ms per frame")
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    path = Path(output).with_name("speed_scaling.png")
    fig.savefig(path, dpi=90, pil_kwargs={"pnginfo": pil_png(True)["pnginfo"]})
    plt.close(fig)
    return path


def report(args) -> str:
    from glshade.gl.renderer import Renderer

    with Renderer(size=(8, 8)) as r:
        device = r.info["GL_RENDERER"]
    levels = [5] if args.quick else [5, 7]
    sizes = [512] if args.quick else [512, 1024]
    frames = 8 if args.quick else args.frames
    out = [f"# glshade speed ({device})", "", "Wall-clock medians of warm frames, ms; "
           "A/B columns interleaved frame by frame.", ""]
    ff = bench.first_frame(512)
    out += ["## First frame (512², 20,480 triangles)", "",
            f"context {ff['context_ms']:.1f} ms, compile + upload {ff['compile_upload_ms']:.1f} ms,"
            f" then {ff['steady_ms']:.2f} ms per frame", ""]
    raw = bench.versus_raw(levels, sizes, frames)
    out += ["## glshade vs raw moderngl (same draw, same RGBA32F readback)", ""]
    out += _table(raw, [("size", lambda r: f"{r['size']}²"), ("triangles", lambda r: str(r["triangles"])),
                        ("glshade ms", lambda r: f"{r['glshade_ms']:.2f}"),
                        ("raw moderngl ms", lambda r: f"{r['raw_ms']:.2f}"),
                        ("ratio", lambda r: f"{r['ratio']:.3f}"),
                        ("image vs raw, max levels", lambda r: str(r["max_levels_vs_raw"]))]) + [""]
    spec = bench.specialised_vs_general(levels, sizes, frames)
    out += ["## Specialised vs general program", ""]
    out += _table(spec, [("scene", lambda r: r["case"]), ("size", lambda r: f"{r['size']}²"),
                         ("triangles", lambda r: str(r["triangles"])),
                         ("specialised ms", lambda r: f"{r['specialised_ms']:.2f}"),
                         ("general ms", lambda r: f"{r['general_ms']:.2f}"),
                         ("general / specialised", lambda r: f"{r['speedup']:.2f}")]) + [""]
    sc = bench.scaling([3, 5, 6] if args.quick else [3, 5, 6, 7, 8],
                       [256, 512] if args.quick else [256, 512, 1024, 2048],
                       [1, 16] if args.quick else [1, 4, 16, 64, 256], frames)
    out += ["## Cost vs triangles, pixels, lights (Phong)", ""]
    for name, unit in (("triangles", "512², 1 light"), ("pixels", "20,480 triangles"),
                       ("lights", "512², 20,480 triangles")):
        pts = sc[name]
        out += [f"* {name} ({unit}): " + ", ".join(f"{x:,} → {y:.2f} ms" for x, y in pts)
                + f"; log-log slope {_growth(pts)}"]
    if args.output:
        plot = _plot(sc, args.output)
        out += ["", f"![cost vs triangles, pixels and lights]({plot.name})" if plot else
                "(install matplotlib for the scaling plot)"]
    from glshade.bench import peers

    rows, skipped = peers.measure([3, 5] if args.quick else [3, 5, 7],
                                  [256] if args.quick else [512, 1024], frames)
    out += ["", *peers.report_lines(rows, skipped)]
    ref = bench.reference_cost([3, 5] if args.quick else [3, 5, 6], 256)
    out += ["", "## The oracle's price: NumPy reference vs GL, 256², Phong", ""]
    out += _table(ref, [("triangles", lambda r: str(r["triangles"])),
                        ("GL ms", lambda r: f"{r['gl_ms']:.2f}"),
                        ("reference ms", lambda r: f"{r['reference_ms']:.0f}"),
                        ("reference / GL", lambda r: f"{r['ratio']:.0f}×")])
    return "\n".join(out) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="glshade bench speed", description=bench.__doc__)
    ap.add_argument("--quick", action="store_true", help="small sweeps (about a minute)")
    ap.add_argument("--frames", type=int, default=30, help="frames per median")
    ap.add_argument("-o", "--output", help="also write the Markdown report here")
    args = ap.parse_args(argv)
    text = report(args)
    print(text, end="")
    if args.output:
        from pathlib import Path

        from glshade.frame import atomic_write
        atomic_write(Path(args.output), lambda f: f.write(text.encode()))
    return 0

"""``glshade bench accuracy`` / ``python -m glshade.bench.accuracy``: run time against error.

Tessellated sphere, torus and ellipsoid meshes are rendered with GL (flat, Gouraud, Phong)
and compared with float64 ray-cast ground truth of the exact surface; the sweep writes
accuracy.json / accuracy.csv (with machine, renderer and versions), PNG plots and a Markdown
report (accuracy.md) into --out.  Errors are in 8-bit levels; times are medians of warm frames.
Presets: ``quick`` (the test suite's sweep, 256², seconds), ``full`` (``make bench``: the main
grid at 512² plus an image-size sweep); any axis given on the command line replaces the
preset's value.  This machine is noisy: compare times within one run, as ratios.
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from glshade.accuracy.sweep import Grid, Options, retime_interleaved, run_grid
from glshade.io.argparser import Parser

FULL_MESHES = {"icosphere": tuple(range(8)), "uv_sphere": (8, 16, 32, 64, 128, 256),
               "torus": (6, 12, 24, 48, 96, 192), "ellipsoid": (1, 2, 3, 4, 5, 6)}
QUICK_MESHES = {"icosphere": (1, 2, 3, 4, 5), "uv_sphere": (), "torus": (), "ellipsoid": ()}
HEATMAPS = (("sphere", "icosphere", 3), ("sphere", "icosphere", 5), ("torus", "torus", 24))


def mesh_specs(levels: dict) -> tuple:
    """((surface, family, level), ...) from {"icosphere": levels, "uv_sphere": segments,
    "torus": minor sections, "ellipsoid": icosphere levels}."""
    out = [("sphere", "icosphere", int(v)) for v in levels.get("icosphere", ())]
    out += [("sphere", "uv_sphere", int(v)) for v in levels.get("uv_sphere", ())]
    out += [("torus", "torus", int(v)) for v in levels.get("torus", ())]
    out += [("ellipsoid", "icosphere", int(v)) for v in levels.get("ellipsoid", ())]
    return tuple(out)


def grids_for(args) -> list[Grid]:
    """The grids a command line asks for: the main grid, plus (full preset, or
    --size-sweep) icosphere levels x shadings at the headline material at more sizes."""
    base = FULL_MESHES if args.preset == "full" else QUICK_MESHES
    levels = {k: (getattr(args, k) if getattr(args, k) is not None else v)
              for k, v in base.items()}
    quick = args.preset == "quick"
    grid = Grid(meshes=mesh_specs(levels), shadings=tuple(args.shadings),
                models=tuple(args.models or (("phong",) if quick else ("phong", "blinn"))),
                shininess=tuple(float(x) for x in (args.shininess or
                                                   ((32,) if quick else (8, 32, 128)))),
                sizes=tuple(args.sizes or ((256,) if quick else (512,))))
    grids = [grid]
    extra = args.size_sweep if args.size_sweep is not None else \
        ([] if quick else [256, 1024])
    extra = [s for s in extra if s not in grid.sizes]
    if extra:
        grids.append(Grid(meshes=mesh_specs({"icosphere": levels["icosphere"]}),
                          shadings=grid.shadings, models=("phong",), shininess=(32.0,),
                          sizes=tuple(extra)))
    return grids


def parser() -> argparse.ArgumentParser:
    ap = Parser(prog="glshade bench accuracy", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--preset", choices=("quick", "full"), default="full")
    ap.add_argument("--out", default="docs/bench", help="output folder (default docs/bench)")
    ap.add_argument("--icosphere", type=int, nargs="*", help="icosphere levels (0-7)")
    ap.add_argument("--uv-sphere", dest="uv_sphere", type=int, nargs="*",
                    help="UV-sphere segment counts (rings = segments / 2)")
    ap.add_argument("--torus", type=int, nargs="*", help="torus minor section counts")
    ap.add_argument("--ellipsoid", type=int, nargs="*", help="ellipsoid icosphere levels")
    ap.add_argument("--shadings", nargs="+", default=["flat", "gouraud", "phong", "adaptive"],
                    choices=["flat", "gouraud", "phong", "adaptive"])
    ap.add_argument("--models", nargs="+", choices=["phong", "blinn"])
    ap.add_argument("--shininess", type=float, nargs="+")
    ap.add_argument("--sizes", type=int, nargs="+", help="square image sizes (pixels)")
    ap.add_argument("--size-sweep", type=int, nargs="*",
                    help="extra sizes for icosphere x shadings at ns 32, Phong model")
    ap.add_argument("--frames", type=int, default=7, help="timed warm frames per point")
    ap.add_argument("--flip", choices=("all", "headline", "none"), default="headline",
                    help="FLIP mean for all points, the ns 32 Phong-model ones, or none")
    ap.add_argument("--flip-max-size", type=int, default=512)
    ap.add_argument("--reference", choices=("all", "headline", "none"), default="headline",
                    help="time the NumPy reference for all points, headline ones, or none")
    ap.add_argument("--metric", default="max_f",
                    help="error metric of the target tables (max_f, p99_f, rmse_f, max, ...)")
    ap.add_argument("--retime", type=int, default=12, metavar="ROUNDS",
                    help="re-time the headline rows round-robin, ROUNDS frames each (0: off)")
    ap.add_argument("--no-plots", action="store_true", help="skip the matplotlib PNGs")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")
    ap.add_argument("--keep-maps", action="store_true",
                    help="also save the heat-map error arrays (heatmaps.npz)")
    ap.add_argument("--from-json", metavar="PATH",
                    help="no sweep: rewrite report and plots from a saved accuracy.json "
                         "(and heatmaps.npz beside it, if any)")
    return ap


def run(args) -> tuple[list[dict], dict]:
    """Run every grid of ``args`` with a progress bar; (rows, meta)."""
    from glshade.accuracy import metrics as accuracy_metrics
    from glshade.accuracy import report as accuracy_report
    from glshade.accuracy import tables as accuracy_tables

    flip_note = accuracy_metrics.flip_available()
    flip = "none" if flip_note else args.flip
    grids = grids_for(args)
    heat = tuple((s, f, lv, sh, "phong", 32.0, 512) for s, f, lv in HEATMAPS
                 for sh in ("gouraud", "phong"))
    opts = Options(frames=args.frames, flip=flip, flip_max_size=args.flip_max_size,
                   reference=args.reference, heatmaps=heat)
    bar = _progress(sum(g.points for g in grids), args.no_progress)
    heatmaps: dict = {}
    t0 = time.perf_counter()
    load_start = os.getloadavg()[0]
    rows = []
    for grid in grids:
        rows += run_grid(grid, opts, progress=bar.step, heatmaps=heatmaps)
    bar.close()
    if args.retime:
        retime_interleaved(accuracy_tables.headline_rows(rows), args.retime)
    meta = accuracy_report.machine_info()
    meta.update({"sweep_s": time.perf_counter() - t0,
                 "load_avg": [load_start, os.getloadavg()[0]], "argv": sys.argv[1:] if args else [],
                 "grids": [g.__dict__ for g in grids], "frames": args.frames,
                 "metric": args.metric, "flip": flip,
                 "flip_note": flip_note or "flip-evaluator imported",
                 "reference": args.reference, "retime_rounds": args.retime})
    meta["heatmaps"] = heatmaps
    return rows, meta


class _progress:
    """tqdm progress bar (plain counter lines when tqdm is missing or disabled)."""

    def __init__(self, total: int, disabled: bool):
        self.bar = None
        if not disabled:
            try:
                from tqdm import tqdm
                self.bar = tqdm(total=total, unit="pt", desc="accuracy sweep", file=sys.stderr)
            except ImportError:
                pass

    def step(self, row: dict) -> None:
        if self.bar is not None:
            self.bar.set_postfix_str(f"{row['family']} {row['level']} {row['shading']} "
                                     f"{row['size']}²", refresh=False)
            self.bar.update(1)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def main(argv=None) -> int:
    """Entry point of ``glshade bench accuracy``; returns the exit status."""
    from glshade.accuracy import report as accuracy_report

    args = parser().parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.from_json:
        rows, meta = accuracy_report.load(Path(args.from_json))
    else:
        rows, meta = run(args)
        if args.keep_maps:
            accuracy_report.save_maps(meta["heatmaps"], out / "heatmaps.npz")
    written = accuracy_report.write_all(rows, meta, out, plots=not args.no_plots)
    print(f"{len(rows)} points in {meta['sweep_s']:.0f} s; wrote "
          + ", ".join(str(p) for p in written))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

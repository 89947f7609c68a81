"""Batch throughput: images per second of one manifest on each engine, in one run.

    python -m glshade.batch.bench [--jobs 1000] [--size 512] [-o docs/bench/batch.md]

The manifest: ``--jobs`` random views on a sphere (seed 0) of a 20,480-triangle icosphere
(subdivisions 5, gold, a point and a directional light) at ``--size``², Phong, PNG.  Each
configuration renders it into a fresh folder: the local engine with 1 and 2 workers, the Dask
LocalCluster with 2, then the same with LP_NUM_THREADS=1 per worker (llvmpipe's rasteriser
threads; by default it starts one per core).  Finally a re-run of the first folder measures
the resume check (every job skipped after verifying).  Times are wall-clock, start-up
included (a warm-up batch starts the local engine's fork server first, as a second batch in
one process finds it; Dask starts its LocalCluster in each run); "steady" leaves out the
time to the first result.  It takes minutes.
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

SCENE = """\
[camera]
eye = [0, 0, 3]
fov_y = 40
[[meshes]]
primitive = "icosphere"
subdivisions = {subdivisions}
material = "gold"
[[lights]]
kind = "point"
position = [2, 2, 3]
[[lights]]
kind = "directional"
direction = [-1, -0.5, -1]
intensity = 0.3
"""
STAGES = ("render", "encode", "hash", "write")
#: (engine, workers, LP_NUM_THREADS or None)
CONFIGS = [("local", 1, None), ("local", 2, None), ("dask", 2, None),
           ("local", 1, 1), ("local", 2, 1), ("dask", 2, 1)]


def make_manifest(folder: Path, jobs: int, size: int, subdivisions: int) -> Path:
    """Write the scene file and a manifest of ``jobs`` sphere views into ``folder``."""
    from glshade.batch import sweeps
    from glshade.io.scenefile import load_scene

    folder.mkdir(parents=True, exist_ok=True)
    scene = folder / "sphere.toml"
    scene.write_text(SCENE.format(subdivisions=subdivisions))
    camera = load_scene(scene).scene.camera
    manifest = folder / "jobs.jsonl"
    lines = sweeps.manifest_lines(manifest, scene, "camera",
                                  sweeps.sphere(camera, jobs, seed=0), Path("out"), "view",
                                  common={"size": [size, size]})
    return sweeps.write_manifest(manifest, lines)


def run_config(root: Path, engine: str, workers: int, lp: int | None, args) -> dict:
    """Render the manifest once with one configuration; returns its row."""
    from glshade.batch.runner import run_batch

    name = f"{engine}{workers}" + (f"_lp{lp}" if lp else "")
    manifest = make_manifest(root / name, args.jobs, args.size, args.subdivisions)
    env = () if lp is None else (("LP_NUM_THREADS", str(lp)),)
    load = os.getloadavg()[0]
    s = run_batch(manifest, workers=workers, engine=engine, env=env, progress=args.progress)
    if s.failed or s.done != args.jobs:
        raise SystemExit(f"{name}: {s.text()}")
    stages: dict[str, list[float]] = {}
    for w in s.per_worker().values():
        for k, v in w["ms"].items():
            stages.setdefault(k, []).append(v)
    busy = sum(w["busy_s"] for w in s.per_worker().values())
    cpu = sum(w["cpu_s"] for w in s.per_worker().values())
    return {"engine": engine, "workers": workers, "lp": lp or "default", "wall": s.wall_s,
            "ips": s.images_per_s, "steady": s.steady_images_per_s,
            **{k: sum(stages[k]) / len(stages[k]) for k in STAGES},
            "busy": busy / (s.wall_s * workers), "cpu": 1e3 * cpu / s.done, "load": load,
            "folder": manifest, "results": s.results}


def resume_row(manifest: Path, progress: bool) -> str:
    from glshade.batch.runner import run_batch

    s = run_batch(manifest, workers=2, progress=progress)
    return (f"Re-run of the finished `{manifest.parent.name}` folder: {s.skipped} skipped, "
            f"{s.done} done in {s.wall_s:.1f} s ({s.skipped / s.wall_s:.0f} jobs/s verified: "
            "sidecar, SHA-256 and a full PNG decode each)")


def fsync_row(folder: Path, nbytes: int, files: int = 200) -> str:
    """What fsync adds to one atomic write of ``nbytes`` (a typical output) in ``folder``:
    ``files`` writes with and without it, interleaved; medians and 90th percentiles."""
    from glshade.frame import atomic_write

    folder.mkdir(parents=True, exist_ok=True)
    data = os.urandom(nbytes)
    times: dict[bool, list[float]] = {True: [], False: []}
    for i in range(files):
        for sync in (True, False):
            t = time.perf_counter()
            atomic_write(folder / f"f{i}_{sync}.bin", lambda f: f.write(data), sync=sync)
            times[sync].append(1e3 * (time.perf_counter() - t))
    q = {k: (statistics.median(v), statistics.quantiles(v, n=10)[-1]) for k, v in times.items()}
    return (f"fsync per image: an atomic write of {nbytes / 1e3:.0f} kB here takes "
            f"{q[False][0]:.2f} ms without fsync (p90 {q[False][1]:.2f}) and {q[True][0]:.2f} ms "
            f"with it (p90 {q[True][1]:.2f}), {files} of each, interleaved; a batch job writes "
            "two files (image and sidecar), neither fsynced (docs/png.md).")


def report(rows: list[dict], resume: str, args, renderer: str, fsync: str = "") -> str:
    base = next((r["ips"] for r in rows if (r["engine"], r["workers"], r["lp"]) ==
                 ("local", 1, "default")), rows[0]["ips"])
    out = [f"# Batch throughput: {args.jobs} jobs, {args.size}x{args.size}, "
           f"icosphere subdivisions {args.subdivisions} ({20 * 4 ** args.subdivisions} "
           f"triangles), Phong, PNG", "",
           f"{renderer}; {os.cpu_count()} CPUs; Python {sys.version.split()[0]}", "",
           "| engine | workers | LP_NUM_THREADS | wall s | images/s | steady images/s | "
           "vs local x1 | render ms | encode ms | hash ms | write ms | CPU ms/image | "
           "workers busy | load avg at start |",
           "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        out.append(f"| {r['engine']} | {r['workers']} | {r['lp']} | {r['wall']:.1f} | "
                   f"{r['ips']:.2f} | {r['steady']:.2f} | {r['ips'] / base:.2f}x | "
                   + "".join(f"{r[k]:.1f} | " for k in STAGES) + f"{r['cpu']:.0f} | "
                   f"{100 * r['busy']:.0f} % | "
                   f"{r['load']:.1f} |")
    out += ["", "render / encode / hash / write: median wall ms per job in each worker "
            "(encode: PNG in memory, glshade.png's default compression; hash: SHA-256 of those "
            "bytes; write: the image and its sidecar, atomically, no fsync), averaged over "
            "workers; CPU ms/image: the workers' process "
            "CPU time (all threads) per image; workers busy: job time / (wall x workers), over "
            "100 % where a job's write overlaps the next job's render; "
            "load avg: the 1-minute load when the run started (this machine is shared).", "",
            resume, "", fsync, ""]
    return "\n".join(out)


def _warm_up(folder: Path) -> None:
    """Start the local engine's fork server (once per process) outside the timed runs, so
    every local configuration starts alike; Dask starts its cluster in each of its runs."""
    from glshade.batch.runner import run_batch

    run_batch(make_manifest(folder, 2, 16, 0), workers=2, progress=False)


def _renderer_name() -> str:
    from glshade.gl.renderer import Renderer

    with Renderer((16, 16)) as r:
        return r.info["GL_RENDERER"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m glshade.batch.bench",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("--jobs", type=int, default=1000)
    ap.add_argument("--size", type=int, default=512, help="square image side in pixels")
    ap.add_argument("--subdivisions", type=int, default=5, help="icosphere subdivisions")
    ap.add_argument("--only", help="comma-separated configuration names, e.g. local1,dask2")
    ap.add_argument("-o", "--output", type=Path, help="also write the Markdown table here")
    ap.add_argument("--keep", type=Path, help="render into this folder (default: a temporary "
                                              "one, removed afterwards)")
    ap.add_argument("--progress", action="store_true", help="show each run's progress bar")
    ap.add_argument("--reverse", action="store_true",
                    help="run the configurations in reverse order (a drift check)")
    args = ap.parse_args(argv)
    configs = CONFIGS
    if args.only:
        wanted = args.only.split(",")
        configs = [c for c in CONFIGS if f"{c[0]}{c[1]}" + (f"_lp{c[2]}" if c[2] else "")
                   in wanted]
    if args.reverse:
        configs = configs[::-1]
    renderer = _renderer_name()
    with tempfile.TemporaryDirectory(prefix="glshade-batch-bench-") as tmp:
        root = args.keep or Path(tmp)
        _warm_up(root / "warm-up")
        rows = []
        for engine, workers, lp in configs:
            t = time.perf_counter()
            rows.append(run_config(root, engine, workers, lp, args))
            print(f"{engine} x{workers} LP_NUM_THREADS={lp or 'default'}: "
                  f"{rows[-1]['ips']:.2f} images/s ({time.perf_counter() - t:.0f} s)",
                  file=sys.stderr)
        typical = statistics.median(Path(r.output).stat().st_size for r in rows[0]["results"])
        text = report(rows, resume_row(rows[0]["folder"], args.progress), args, renderer,
                      fsync_row(root / "fsync", int(typical)))
    print(text)
    if args.output:
        args.output.parent.mkdir(parents=True, exist_ok=True)
        args.output.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""``python -m glshade.bench.plugin``: what one snapshot test costs in the pytest plugin, with
float frames (``glshade_dtype = float32``) against 8-bit frames (the default for PNG
baselines), measured in one process, the two paths interleaved test by test.

A "test" is what the plugin does for ``frame = glshade_renderer.render(scene, shading);
glshade_snapshot.assert_match(frame)``: a warm frame, then the comparison with a stored PNG
baseline (read, quantise, diff).  Scenes: icospheres of 1,280 / 20,480 triangles, Phong, one
point light, at 256² (the plugin's default size), 512² and 1024².
"""
from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

from glshade.bench.speed import LEVEL_TRIANGLES, sphere_scene
from glshade.bench.writer import Timing
from glshade.testing.render import SnapshotRenderer
from glshade.testing.snapshot import GlshadeSnapshot, SnapshotSession


def _snapshot(session: SnapshotSession, folder: Path) -> GlshadeSnapshot:
    """A fresh fixture, as pytest gives each test (one unnamed snapshot per test)."""
    return GlshadeSnapshot(session, folder / "test_bench.py", "test_case", "test_bench.py::t")


def measure(levels, sizes, tests: int) -> list[dict]:
    """Per (size, triangles): median ms per test on each path, their ratio, ms saved."""
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        session = SnapshotSession(update=False, artifacts=folder / "art", baseline_dir="b",
                                  extension=".png", rerun=lambda nodeid: nodeid)
        for size in sizes:
            paths = {dt: SnapshotRenderer("gl", (size, size), dt) for dt in ("float32", "uint8")}
            for level in levels:
                rows.append(_cell(paths, sphere_scene(level), session, folder, tests))
                rows[-1].update(size=size, triangles=LEVEL_TRIANGLES[level])
            for r in paths.values():
                r.close()
    return rows


def _cell(paths: dict, scene, session, folder: Path, tests: int) -> dict:
    update = SnapshotSession(**{**session.__dict__, "update": True})
    _snapshot(update, folder).assert_match(paths["float32"].render(scene))   # the baseline
    times: dict[str, list[float]] = {dt: [] for dt in paths}
    render: dict[str, list[float]] = {dt: [] for dt in paths}
    for _ in range(tests + 1):                     # the first round warms both paths up
        for dt, renderer in paths.items():
            t = time.perf_counter()
            frame = renderer.render(scene)
            t1 = time.perf_counter()
            report = _snapshot(session, folder).assert_match(frame)
            times[dt].append(1e3 * (time.perf_counter() - t))
            render[dt].append(1e3 * (t1 - t))
            if not report.passed:
                raise AssertionError(f"{dt}: the frame does not match its own baseline")
    f, u = Timing(times["float32"][1:]), Timing(times["uint8"][1:])
    rf, ru = Timing(render["float32"][1:]), Timing(render["uint8"][1:])
    for path in folder.rglob("*.png"):
        path.unlink()
    return {"float_ms": f, "uint8_ms": u, "ratio": f / u, "saved_ms": f - u,
            "render_float_ms": rf, "render_uint8_ms": ru, "render_ratio": rf / ru}


def lines(rows: list[dict], tests: int) -> list[str]:
    """The Markdown section: one row per cell, the load average beside it."""
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    out = ["## The pytest plugin: ms per snapshot test, float vs 8-bit frames", "",
           f"render + `assert_match` against a PNG baseline; median (min–max) of {tests} tests "
           f"per path, interleaved; load average {load} ({os.cpu_count()} CPUs)", "",
           "| size | triangles | float32 frames ms | uint8 frames ms | float / uint8 | saved ms "
           "| of which render: float / uint8 ms |", "|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        out.append(f"| {r['size']}² | {r['triangles']:,} | {r['float_ms'].cell()} | "
                   f"{r['uint8_ms'].cell()} | {r['ratio']:.2f} | {r['saved_ms']:.2f} | "
                   f"{float(r['render_float_ms']):.2f} / {float(r['render_uint8_ms']):.2f} "
                   f"({r['render_ratio']:.2f}×) |")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m glshade.bench.plugin", description=__doc__)
    ap.add_argument("--tests", type=int, default=20, help="tests timed per path and cell")
    ap.add_argument("--quick", action="store_true", help="256² only, 1,280 triangles")
    ap.add_argument("-o", "--output", help="also write the Markdown section to this file")
    args = ap.parse_args(argv)
    levels, sizes = ([3], [256]) if args.quick else ([3, 5], [256, 512, 1024])
    text = "\n".join(lines(measure(levels, sizes, args.tests), args.tests)) + "\n"
    print(text, end="")
    if args.output:
        Path(args.output).write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""A fresh process's first frame, glshade against raw moderngl, process by process in turn.

    python -m glshade.bench.first_frame [--quick] [--level 7] [--size 512] [--runs 5] [-o FILE]

Each run is a new Python process that loads the icosphere's arrays (positions, faces, analytic
normals; untimed) and then times, wall-clock and process CPU:

* ``import``: glshade's renderer and model modules, or ``import moderngl`` for raw;
* ``context``: ``Renderer(size)``, or ``moderngl.create_standalone_context(backend="egl")``;
* ``first``: what the issue's goal (<= 0.25 s) counts -- glshade: ``Mesh`` (validation,
  normals, zero-area check) + ``Scene`` + the first ``render(dtype="uint8")`` (plan with the
  closedness test for culling, shader compile, upload, draw, readback); raw:
  :class:`glshade.bench.raw.RawPhong` (compile, upload) + its first frame, with its ``Mesh``
  built untimed before;
* ``second``: the next frame, for scale.

Each process is :mod:`glshade.bench.first_frame_child`, which imports nothing heavy before
its clock starts.  glshade and raw processes alternate, so the machine's load hits both
alike; the ratios are medians of the per-pair ratios.  EGL context creation and the shader
compile are paid by both.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from glshade.bench.first_frame_child import STAGES, SYSTEMS

__all__ = ["GOAL_MS", "STAGES", "SYSTEMS", "main", "measure", "report_lines", "summary"]
GOAL_MS = 250.0   # the goal for a fresh process's Mesh + first frame, ms


def measure(level: int = 7, size: int = 512, runs: int = 5) -> dict:
    """``runs`` fresh processes per system, alternating; returns ``{"level", "triangles",
    "size", "runs": {system: [stage dict, ...]}, "load": (1, 5, 15 min)}``."""
    from glshade.bench.peers import sphere_arrays

    out: dict = {"level": level, "triangles": 20 * 4 ** level, "size": size,
                 "runs": {s: [] for s in SYSTEMS}}
    with tempfile.TemporaryDirectory() as tmp:
        arrays = Path(tmp) / "sphere.npz"
        sphere_arrays(level, arrays)
        for _ in range(runs):
            for system in SYSTEMS:
                proc = subprocess.run(
                    [sys.executable, "-m", "glshade.bench.first_frame_child", system,
                     str(arrays), str(size)],
                    capture_output=True, text=True, check=False)
                if proc.returncode:
                    raise RuntimeError(f"first frame ({system}) failed:\n{proc.stderr[-2000:]}")
                out["runs"][system].append(json.loads(proc.stdout.strip().splitlines()[-1]))
    out["load"] = os.getloadavg()
    return out


def summary(result: dict) -> dict:
    """Median ms per system and stage (``"{stage}_ms"``, ``"{stage}_cpu_ms"``), and
    ``ratio`` / ``cpu_ratio``: median over the pairs of glshade's ``first`` / raw's."""
    runs = result["runs"]
    med = {s: {k: statistics.median(r[k] for r in runs[s]) for k in runs[s][0]}
           for s in SYSTEMS}
    pairs = list(zip(runs["glshade"], runs["raw"], strict=True))
    return {"median": med,
            "ratio": statistics.median(g["first_ms"] / r["first_ms"] for g, r in pairs),
            "cpu_ratio": statistics.median(g["first_cpu_ms"] / r["first_cpu_ms"]
                                           for g, r in pairs)}


def report_lines(result: dict) -> list[str]:
    """The Markdown section of the first-frame measurement."""
    s = summary(result)
    load = ", ".join(f"{x:.1f}" for x in result["load"])
    n = len(result["runs"]["glshade"])
    out = [f"## First frame in a fresh process ({result['triangles']:,} triangles, "
           f"{result['size']}², 8-bit)", "",
           f"Median ms of {n} fresh processes per system, glshade and raw taking turns "
           f"(`python -m glshade.bench.first_frame`); load average {load} "
           f"({os.cpu_count()} CPUs). first: glshade's Mesh + Scene + first render "
           "(checks, plan, compile, upload, draw, readback); raw: compile, upload and first "
           "frame (its Mesh built untimed).", "",
           "| system | import ms | context ms | first ms (≤ 250) | first CPU ms | "
           "second frame ms |", "|---|---:|---:|---:|---:|---:|"]
    for system in SYSTEMS:
        m = s["median"][system]
        out.append(f"| {'raw moderngl' if system == 'raw' else 'glshade'} | "
                   f"{m['import_ms']:.1f} | {m['context_ms']:.1f} | {m['first_ms']:.1f} | "
                   f"{m['first_cpu_ms']:.1f} | {m['second_ms']:.1f} |")
    g = s["median"]["glshade"]["first_ms"]
    out += ["", f"glshade's first / raw's: {s['ratio']:.2f}× wall, {s['cpu_ratio']:.2f}× CPU; "
            f"{g:.0f} ms against the goal of {GOAL_MS:.0f} ms: "
            f"{'met' if g <= GOAL_MS else 'not met'} at this load.", ""]
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m glshade.bench.first_frame",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="20,480 triangles, 256², 2 runs")
    ap.add_argument("--level", type=int, default=7, help="icosphere subdivisions (7: 327,680)")
    ap.add_argument("--size", type=int, default=512, help="frame side, pixels")
    ap.add_argument("--runs", type=int, default=5, help="processes per system")
    ap.add_argument("-o", "--output", help="also write the Markdown here")
    args = ap.parse_args(argv)
    if args.quick:
        args.level, args.size, args.runs = 5, 256, 2
    text = "\n".join(report_lines(measure(args.level, args.size, args.runs)))
    print(text)
    if args.output:
        with open(args.output, "w") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

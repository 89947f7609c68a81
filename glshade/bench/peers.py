"""``glshade bench speed`` peer table: glshade against raw moderngl, VTK (PyVista)
and pyrender on the same icosphere, every configuration in its own process.

Scene: icosphere of 1,280 / 20,480 / 327,680 triangles (radius 1, analytic normals), one point
light, camera at distance 3.2, frame = clear + draw + readback into NumPy.  Per configuration:
``first_ms`` (arrays in memory and a context made -> first frame in NumPy: mesh build, checks,
upload, compile), ``frame_ms`` (median of warm frames), ``rss_mb`` (peak resident memory of
the process).  Peers that are not installed, or cannot open a headless context, are skipped
with the reason.  ``python -m glshade.bench.peers --one SYSTEM ...`` runs one configuration.
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

# name -> (kind, options); glshade options go to Renderer(...) / render(...)
SYSTEMS: dict[str, tuple[str, dict[str, Any]]] = {
    "glshade float": ("glshade", {}),
    "glshade 8-bit": ("glshade", {"dtype": "uint8"}),
    "glshade 8-bit + depth readback": ("glshade", {"dtype": "uint8", "depth": True}),
    "glshade 8-bit + frame.depth": ("glshade", {"dtype": "uint8", "depth": True, "use": 1}),
    "glshade 8-bit 4x MSAA": ("glshade", {"dtype": "uint8", "samples": 4}),
    "glshade 8-bit sRGB": ("glshade", {"dtype": "uint8", "srgb": True}),
    "raw moderngl RGBA8": ("raw", {"dtype": "f1"}),
    "raw moderngl RGBA32F": ("raw", {"dtype": "f4"}),
    "raw moderngl RGBA8 4x MSAA": ("raw", {"dtype": "f1", "samples": 4}),
    "VTK (PyVista) AA off, culling": ("vtk", {}),
    "pyrender (4x MSAA)": ("pyrender", {}),
}
LEVELS = {3: 1280, 5: 20480, 7: 327680}
EYE_DISTANCE = 3.2
LIGHT = (2.0, 2.0, 3.0)


def _rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _time_frames(fn, frames: int) -> dict:
    """First call and median of ``frames`` further calls, wall-clock and process CPU ms (CPU
    time counts llvmpipe's render threads too, and barely moves with other jobs' load)."""
    def once():
        t, c = time.perf_counter(), time.process_time()
        fn()
        return 1e3 * (time.perf_counter() - t), 1e3 * (time.process_time() - c)

    first = once()
    warm = [once() for _ in range(frames)]
    return {"first_ms": first[0], "first_cpu_ms": first[1],
            "frame_ms": statistics.median(w for w, _ in warm),
            "cpu_ms": statistics.median(c for _, c in warm)}


def _scene(arrays):
    """The benchmark Scene around the given arrays (builds gs.Mesh and its checks)."""
    from glshade.model.camera import Camera
    from glshade.model.lights import PointLight
    from glshade.model.material import Material
    from glshade.model.mesh import Mesh
    from glshade.model.scene import Scene

    mesh = Mesh(arrays["positions"], arrays["faces"], normals=arrays["normals"],
                material=Material(specular=(0.4,) * 3, shininess=32.0))
    return Scene(meshes=[mesh], camera=Camera(eye=(0, 0, EYE_DISTANCE)),
                 lights=[PointLight(position=LIGHT, attenuation=(1, 0.05, 0.01))])


def _glshade(arrays, size, frames, opts):
    from glshade.gl.renderer import Renderer

    samples, use = opts.pop("samples", 1), opts.pop("use", 0)
    r = Renderer(size=(size, size), samples=samples)
    state = {}

    def frame():
        if "scene" not in state:
            state["scene"] = _scene(arrays)
        f = r.render(state["scene"], **opts)
        return f.depth if use else f.color

    return _time_frames(frame, frames)


def _raw(arrays, size, frames, opts):
    import moderngl

    from glshade.bench.raw import RawPhong

    ctx = moderngl.create_standalone_context(
        backend="egl")  # type: ignore[arg-type]  # moderngl's stub types each setting as a dict
    scene = _scene(arrays)   # untimed: the raw floor times GL work only
    state = {}

    def frame():
        if "raw" not in state:
            state["raw"] = RawPhong(ctx, scene, (size, size), **opts)
        return state["raw"].frame()

    return _time_frames(frame, frames)


def _vtk(arrays, size, frames, opts):
    import numpy as np
    import pyvista as pv

    pl = pv.Plotter(off_screen=True, window_size=(size, size))
    pl.disable_anti_aliasing()
    state = {}

    def frame():
        if "mesh" not in state:
            f = arrays["faces"]
            cells = np.hstack([np.full((len(f), 1), 3), f]).astype(np.int64).ravel()
            poly = pv.PolyData(arrays["positions"], cells)
            poly.point_data["Normals"] = arrays["normals"]
            state["mesh"] = pl.add_mesh(poly, smooth_shading=True, culling="back",
                                        specular=0.4, specular_power=32.0)
            pl.remove_all_lights()
            pl.add_light(pv.Light(position=LIGHT, light_type="scene light", positional=True))
            pl.camera.position, pl.camera.focal_point = (0, 0, EYE_DISTANCE), (0, 0, 0)
            pl.camera.up = (0, 1, 0)
        pl.render()   # screenshot() renders only the first time; a no-op before that
        return pl.screenshot(return_img=True)

    return _time_frames(frame, frames)


def _pyrender(arrays, size, frames, opts):
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    import numpy as np
    import pyrender
    import trimesh

    r = pyrender.OffscreenRenderer(size, size)
    state = {}

    def frame():
        if "scene" not in state:
            tm = trimesh.Trimesh(arrays["positions"], arrays["faces"],
                                 vertex_normals=arrays["normals"], process=False)
            scene = pyrender.Scene(ambient_light=(0.1, 0.1, 0.1))
            scene.add(pyrender.Mesh.from_trimesh(tm, smooth=True))
            scene.add(pyrender.PointLight(intensity=10.0), pose=_pose(np, LIGHT))
            scene.add(pyrender.PerspectiveCamera(yfov=0.8), pose=_pose(np, (0, 0, EYE_DISTANCE)))
            state["scene"] = scene
        return r.render(state["scene"])

    return _time_frames(frame, frames)


def _pose(np, position):
    pose = np.eye(4)
    pose[:3, 3] = position
    return pose


RUNNERS = {"glshade": _glshade, "raw": _raw, "vtk": _vtk, "pyrender": _pyrender}


def run_one(system: str, mesh_file: str, size: int, frames: int) -> dict:
    """Run one configuration in this process; the dict of its numbers."""
    import numpy as np

    kind, opts = SYSTEMS[system]
    with np.load(mesh_file) as z:
        arrays = {k: z[k] for k in z.files}
    out = RUNNERS[kind](arrays, size, frames, dict(opts))
    out["rss_mb"] = _rss_mb()
    return out


def sphere_arrays(level: int, path: Path) -> None:
    from glshade.model.primitives import icosphere

    m = icosphere(level)
    import numpy as np
    assert m.normals is not None  # Mesh computes them when none are given
    np.savez(path, positions=m.positions, faces=m.faces, normals=m.normals)


def measure(levels, sizes, frames: int, systems=None) -> tuple[list[dict], dict]:
    """Rows {system, triangles, size, first_ms, frame_ms, rss_mb} and {system: skip reason}."""
    rows, skipped = [], {}
    with tempfile.TemporaryDirectory() as tmp:
        for level in levels:
            path = Path(tmp) / f"ico{level}.npz"
            sphere_arrays(level, path)
            for size in sizes:
                for system in systems or SYSTEMS:
                    if system in skipped:
                        continue
                    cmd = [sys.executable, "-m", "glshade.bench.peers", "--one", system,
                           "--mesh", str(path), "--size", str(size), "--frames", str(frames)]
                    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
                    if p.returncode != 0:
                        lines = (p.stderr or p.stdout).strip().splitlines() or ["no output"]
                        skipped[system] = lines[-1][:200]
                        continue
                    rows.append({"system": system, "triangles": LEVELS[level], "size": size,
                                 **json.loads(p.stdout.strip().splitlines()[-1])})
    return rows, skipped


RATIOS = [  # (label, numerator system, denominator system, target)
    ("glshade 8-bit / raw RGBA8", "glshade 8-bit", "raw moderngl RGBA8", "<= 1.10"),
    ("glshade float / raw RGBA32F", "glshade float", "raw moderngl RGBA32F", ""),
    ("glshade 8-bit / VTK", "glshade 8-bit", "VTK (PyVista) AA off, culling", "< 1"),
    ("pyrender / glshade 8-bit 4x MSAA", "pyrender (4x MSAA)", "glshade 8-bit 4x MSAA", ">= 4"),
    ("depth readback / colour only", "glshade 8-bit + depth readback", "glshade 8-bit", "<= 1.15"),
    ("frame.depth used / colour only", "glshade 8-bit + frame.depth", "glshade 8-bit", ""),
    ("glshade 4x MSAA / raw 4x MSAA", "glshade 8-bit 4x MSAA", "raw moderngl RGBA8 4x MSAA",
     "<= 1.25"),
    ("sRGB write / linear 8-bit", "glshade 8-bit sRGB", "glshade 8-bit", ""),
]


def _cell_table(rows, systems, key: str, fmt: str) -> list[str]:
    cells = sorted({(r["triangles"], r["size"]) for r in rows})
    get = {(r["system"], r["triangles"], r["size"]): r[key] for r in rows}
    out = ["| system | " + " | ".join(f"{t:,} @ {s}²" for t, s in cells) + " |",
           "|---|" + "---:|" * len(cells)]
    for system in systems:
        vals = [get.get((system, t, s)) for t, s in cells]
        if any(v is not None for v in vals):
            out.append(f"| {system} | " + " | ".join("–" if v is None else format(v, fmt)
                                                    for v in vals) + " |")
    return out


def ratio_table(rows, key: str = "cpu_ms") -> list[str]:
    cells = sorted({(r["triangles"], r["size"]) for r in rows})
    get = {(r["system"], r["triangles"], r["size"]): r[key] for r in rows}
    out = [f"| ratio ({key}) | target | " + " | ".join(f"{t:,} @ {s}²" for t, s in cells)
           + " |", "|---|---|" + "---:|" * len(cells)]
    for label, num, den, target in RATIOS:
        vals = [(get.get((num, t, s)), get.get((den, t, s))) for t, s in cells]
        if any(a and b for a, b in vals):
            out.append(f"| {label} | {target} | " + " | ".join(
                f"{a / b:.2f}" if a and b else "–" for a, b in vals) + " |")
    return out


def report_lines(rows, skipped) -> list[str]:
    """The peer section of the speed report (Markdown lines)."""
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    out = ["## Peers: every configuration in its own process", "",
           f"Icosphere, one point light, camera at distance {EYE_DISTANCE}; frame = clear + draw"
           f" + readback into NumPy.  Load average at the end: {load}.", "",
           "Warm frame, median process CPU ms (all threads; robust to other jobs' load):", "",
           *_cell_table(rows, SYSTEMS, "cpu_ms", ".2f"), "",
           "Warm frame, median wall-clock ms:", "", *_cell_table(rows, SYSTEMS, "frame_ms", ".2f"),
           "", *ratio_table(rows, "cpu_ms"), "", *ratio_table(rows, "frame_ms"), "",
           "First frame, wall ms / CPU ms (arrays in memory and a context made -> first image "
           "in NumPy; glshade includes building gs.Mesh and its checks):", "",
           *_cell_table(rows, SYSTEMS, "first_ms", ".0f"), "",
           *_cell_table(rows, SYSTEMS, "first_cpu_ms", ".0f"), "",
           "Peak RSS of the process, MB:", "", *_cell_table(rows, SYSTEMS, "rss_mb", ".0f"), ""]
    for system, why in skipped.items():
        out.append(f"* skipped {system}: {why}")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m glshade.bench.peers")
    ap.add_argument("--one", choices=list(SYSTEMS), required=True)
    ap.add_argument("--mesh", required=True)
    ap.add_argument("--size", type=int, required=True)
    ap.add_argument("--frames", type=int, default=20)
    args = ap.parse_args(argv)
    print(json.dumps(run_one(args.one, args.mesh, args.size, args.frames)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

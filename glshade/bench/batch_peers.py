"""Images per second end to end, on one manifest: ``glshade batch`` against the stacks a user
would otherwise write, same number of processes, PNG files out, in one run.

    python -m glshade.bench.batch_peers [--jobs 240] [--sizes 512,1024] [-o FILE]

The manifest is the batch bench's (:mod:`glshade.batch.bench`): ``--jobs`` random views of
a 20,480-triangle gold icosphere, Phong, sRGB PNG.  Each system renders every view and
writes one PNG per view, split over ``--workers`` processes (view i to process i mod n):

* ``glshade batch`` (the local engine; its defaults: the "fast" PNG encoder, the writer
  thread, sidecars);
* hand-written moderngl + Pillow: a standalone EGL context, a Phong program
  (:class:`glshade.bench.raw.RawPhong`), one RGBA8 draw and readback per view, flipped and
  saved with ``Image.save(path)`` -- Pillow's defaults, as a user writes it;
* pyrender + Pillow, and PyVista (VTK) with ``Plotter.screenshot(path)``, where installed.

images/s: views / wall seconds from the start of the processes to the last file (start-up
included: interpreter, imports, contexts).  CPU ms/image: the CPU time of every process of
the system per image: ``RUSAGE_CHILDREN`` of the processes this bench starts and waits for,
plus, for glshade, its workers' CPU from the batch summary (they are children of the local
engine's fork server, which nobody waits for).  ``--one SYSTEM`` runs one process of a peer
(used internally).
"""
from __future__ import annotations

import argparse
import json
import os
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PEERS = ("raw", "pyrender", "pyvista")
TITLES = {"glshade": "glshade batch", "raw": "hand-written moderngl + Pillow",
          "pyrender": "pyrender + Pillow", "pyvista": "PyVista (VTK) screenshot"}


def manifest_views(manifest: Path) -> list[dict]:
    """The view of each manifest line: {"camera": its camera table, "name": its output's
    file name}."""
    out = []
    for line in manifest.read_text().splitlines():
        job = json.loads(line)
        out.append({"camera": job["camera"], "name": Path(job["output"]).name})
    return out


def view_scene(folder: Path, camera: dict):
    """The bench's Scene (``folder``/sphere.toml) seen from ``camera`` (a manifest line's
    camera table)."""
    import dataclasses

    from glshade.io.scenefile import load_scene

    base = load_scene(folder / "sphere.toml").scene
    return base.replace(camera=dataclasses.replace(
        base.camera, **{k: tuple(v) for k, v in camera.items()}))  # type: ignore[arg-type]  # Vec3Like in


def _run_raw(folder: Path, views, size: int, out: Path) -> None:
    """The hand-written stack: moderngl on EGL, RawPhong's program, Pillow's PNG writer."""
    import moderngl
    from PIL import Image

    from glshade.bench.raw import RawPhong

    ctx = moderngl.create_standalone_context(backend="egl")  # type: ignore[arg-type]  # stub: dict
    raw = None
    for view in views:
        scene = view_scene(folder, view["camera"])
        if raw is None:
            raw = RawPhong(ctx, scene, (size, size), dtype="f1")
        else:
            raw.set_view(scene)
        rgba = raw.frame()
        Image.fromarray(rgba[::-1, :, :3]).save(out / view["name"])


def _run_pyrender(folder: Path, views, size: int, out: Path) -> None:
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    import numpy as np
    import pyrender
    import trimesh
    from PIL import Image

    from glshade.model.primitives import icosphere

    m = icosphere(5)
    tm = trimesh.Trimesh(m.positions, m.faces, vertex_normals=m.normals, process=False)
    scene = pyrender.Scene(ambient_light=(0.1, 0.1, 0.1))
    scene.add(pyrender.Mesh.from_trimesh(tm, smooth=True))
    scene.add(pyrender.PointLight(intensity=10.0), pose=_pose(np, (2, 2, 3)))
    cam = scene.add(pyrender.PerspectiveCamera(yfov=np.radians(40)), pose=np.eye(4))
    r = pyrender.OffscreenRenderer(size, size)
    for view in views:
        scene.set_pose(cam, _look_at(np, view["camera"]["eye"], view["camera"].get("up")))
        color, _ = r.render(scene)
        Image.fromarray(color).save(out / view["name"])
    r.delete()


def _run_pyvista(folder: Path, views, size: int, out: Path) -> None:
    import pyvista as pv

    pl = pv.Plotter(off_screen=True, window_size=[size, size])
    pl.add_mesh(pv.Icosphere(nsub=5), smooth_shading=True, culling="back", specular=0.4,
                specular_power=32.0, color="gold")
    pl.remove_all_lights()
    pl.add_light(pv.Light(position=(2, 2, 3), light_type="scene light", positional=True))
    pl.camera.focal_point, pl.camera.view_angle = (0, 0, 0), 40.0
    for view in views:
        pl.camera.position = tuple(view["camera"]["eye"])
        pl.camera.up = tuple(view["camera"].get("up", (0, 1, 0)))
        pl.render()
        pl.screenshot(str(out / view["name"]))
    pl.close()


def _pose(np, position):
    pose = np.eye(4)
    pose[:3, 3] = position
    return pose


def _look_at(np, eye, up=None):
    """Camera-to-world pose of a camera at ``eye`` looking at the origin."""
    eye = np.asarray(eye, float)
    back = eye / np.linalg.norm(eye)
    right = np.cross(np.asarray(up or (0, 1, 0), float), back)
    right /= np.linalg.norm(right)
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = right, np.cross(back, right), back, eye
    return pose


RUNNERS = {"raw": _run_raw, "pyrender": _run_pyrender, "pyvista": _run_pyvista}


def run_peer(system: str, manifest: Path, size: int, workers: int, out: Path) -> dict:
    """One system over the manifest in ``workers`` child processes; its numbers."""
    out.mkdir(parents=True, exist_ok=True)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    if system == "glshade":
        cmd = [[sys.executable, "-m", "glshade", "batch", str(manifest), "--workers",
                str(workers), "--no-progress"]]
    else:
        cmd = [[sys.executable, "-m", "glshade.bench.batch_peers", "--one", system,
                "--manifest", str(manifest), "--size", str(size), "--index", str(i),
                "--of", str(workers), "--out", str(out)] for i in range(workers)]
    procs = [subprocess.Popen(c, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for c in cmd]
    results = [p.communicate() + (p.returncode,) for p in procs]
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    failed = [err.strip().splitlines()[-1] if err.strip() else f"exit {rc}"
              for _, err, rc in results if rc != 0]
    if failed:
        return {"system": system, "skipped": failed[0][:200]}
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if system == "glshade":  # its workers are the fork server's children, not ours
        cpu += sum(float(x) for x in re.findall(r"([\d.]+) s CPU", results[0][0]))
    images = len(manifest_views(manifest))
    return {"system": system, "size": size, "wall": wall, "ips": images / wall,
            "cpu_ms": 1e3 * cpu / images, "summary": results[0][0].strip().splitlines()[:1]}


def measure(root: Path, jobs: int, sizes, workers: int, systems) -> list[dict]:
    """Rows per (size, system), each in a fresh output folder."""
    from glshade.batch.bench import make_manifest

    rows = []
    for size in sizes:
        for system in systems:
            folder = root / f"{system}{size}"
            manifest = make_manifest(folder, jobs, size, 5)
            row = run_peer(system, manifest, size, workers, folder / "out")
            rows.append(row)
            print(f"{size} {system}: " + (f"{row['ips']:.2f} images/s, {row['cpu_ms']:.0f} "
                                          f"CPU ms/image" if "ips" in row else
                                          f"skipped: {row['skipped']}"), file=sys.stderr)
    return rows


def report(rows: list[dict], jobs: int, workers: int) -> str:
    """The Markdown section: per size, images/s, CPU ms/image and glshade's ratio to each."""
    out = [f"## End to end against the stacks a user would write ({jobs} views, {workers} "
           "processes each, PNG)", "",
           f"`python -m glshade.bench.batch_peers`; {os.cpu_count()} CPUs, load average "
           f"{os.getloadavg()[0]:.1f} at the end.", "",
           "| size | system | images/s | CPU ms/image | glshade batch's images/s vs this |",
           "|---:|---|---:|---:|---:|"]
    skipped = {}
    for row in rows:
        if "ips" not in row:
            skipped[row["system"]] = row["skipped"]
            continue
        ours = next(r for r in rows if r.get("size") == row["size"] and
                    r["system"] == "glshade")
        out.append(f"| {row['size']}² | {TITLES[row['system']]} | {row['ips']:.2f} | "
                   f"{row['cpu_ms']:.0f} | {ours['ips'] / row['ips']:.2f}x |")
    out += ["", "images/s: views / wall seconds, process start-up included; CPU ms/image: all "
            "the system's processes per image (glshade: the batch process and, from its "
            "summary, its workers). The hand-written stack draws one point light (the "
            "manifest's scene has a point and a directional light), into a linear RGBA8 "
            "target; glshade draws both into GL's sRGB target."]
    for system, why in skipped.items():
        out.append(f"\n{TITLES[system]}: not measured ({why}).")
    return "\n".join(out) + "\n"


def _one(args) -> int:
    views = manifest_views(args.manifest)[args.index::args.of]
    RUNNERS[args.one](args.manifest.parent, views, args.size, args.out)
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m glshade.bench.batch_peers",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("--jobs", type=int, default=240)
    ap.add_argument("--sizes", default="512,1024")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--systems", default="glshade," + ",".join(PEERS))
    ap.add_argument("-o", "--output", type=Path, help="append the section to this file")
    ap.add_argument("--one", choices=PEERS, help=argparse.SUPPRESS)
    ap.add_argument("--manifest", type=Path, help=argparse.SUPPRESS)
    ap.add_argument("--size", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--index", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--of", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--out", type=Path, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.one:
        return _one(args)
    with tempfile.TemporaryDirectory(prefix="glshade-batch-peers-") as tmp:
        rows = measure(Path(tmp), args.jobs, [int(s) for s in args.sizes.split(",")],
                       args.workers, args.systems.split(","))
    text = report(rows, args.jobs, args.workers)
    print(text)
    if args.output:
        with open(args.output, "a", encoding="utf-8") as f:
            f.write("\n" + text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""``python -m glshade.bench.vertex_cache``: does vertex-cache ordering of the triangles pay on
this GL device?  The 327,680-triangle icosphere drawn in its own order, in the order
meshoptimizer's ``optimize_vertex_cache`` gives (if the package is installed), each also with
its vertices renumbered in first-use order ("+ fetch": sequential vertex reads), and shuffled
(the control: how much the device cares about order at all), and the shuffled order
reordered by meshoptimizer (what it recovers of a mesh stored in a poor order); 8-bit
frames, Phong, one light.

Each order has its own Renderer (so each keeps its cached plan), frames interleaved order by
order, in ``rounds`` rounds of ``frames`` frames: a median per round, so drift shows.  Also
the reorder's cost, vertices shaded per triangle under two cache models (ACMR of a 32-entry
FIFO, what GPU vertex caches are tuned for; and Mesa's draw module as llvmpipe runs it:
segments of 1024 indices, each deduplicated through a 256-entry direct-mapped map), and
whether each image equals the original order's byte for byte (a triangle's vertex order is
kept; only the order of the triangles changes, and vertex renumbering moves no vertex).
"""
from __future__ import annotations

import argparse
import os
import time

import numpy as np

from glshade.bench.speed import sphere_scene
from glshade.bench.writer import Timing
from glshade.gl.renderer import Renderer
from glshade.model.mesh import Mesh
from glshade.model.scene import Scene


def meshopt_order(faces: np.ndarray, vertices: int):
    """(faces reordered by meshoptimizer (F, 3) int64, ms it took), or None without it."""
    try:
        import meshoptimizer
    except ImportError:
        return None
    flat = np.ascontiguousarray(faces, np.uint32).reshape(-1)
    out = np.empty_like(flat)
    t = time.perf_counter()
    meshoptimizer.optimize_vertex_cache(out, flat, len(flat), vertices)
    return out.reshape(-1, 3).astype(np.int64), 1e3 * (time.perf_counter() - t)


def fifo_acmr(faces: np.ndarray, cache: int = 32) -> float:
    """Vertices transformed per triangle through a ``cache``-entry FIFO post-transform cache
    (0.5 is the limit of a large regular mesh, 3 no reuse at all)."""
    stamp = np.full(int(faces.max()) + 1, -(1 << 40), np.int64)  # insertion count per vertex
    misses = 0
    for v in faces.reshape(-1).tolist():
        if misses - stamp[v] >= cache:
            stamp[v] = misses
            misses += 1
    return misses / len(faces)


def first_use_order(faces: np.ndarray, vertices: int) -> np.ndarray:
    """(V,) new index of each of ``vertices`` vertices: numbered in the order the faces first
    use them, unused ones last."""
    flat = faces.reshape(-1)
    first = np.full(vertices, len(flat), np.int64)
    np.minimum.at(first, flat, np.arange(len(flat)))
    new = np.empty(vertices, np.int64)
    new[np.argsort(first, kind="stable")] = np.arange(vertices)
    return new


def vsplit_acmr(faces: np.ndarray, segment: int = 1024, slots: int = 256) -> float:
    """Vertices shaded per triangle by Mesa's draw module (draw_pt_vsplit.c): the index
    stream is cut into ``segment``-index runs, and within a run an index is shaded again
    unless the ``slots``-entry direct-mapped map (slot = index % slots) still holds it."""
    idx = faces.reshape(-1).tolist()
    misses = 0
    for start in range(0, len(idx), segment):
        held = [-1] * slots
        for v in idx[start:start + segment]:
            if held[v % slots] != v:
                held[v % slots] = v
                misses += 1
    return misses / len(faces)


def _with_faces(scene: Scene, faces: np.ndarray, renumber: bool = False) -> Scene:
    """The scene with its mesh's faces in this order (and its vertices renumbered)."""
    m = scene.meshes[0]
    positions, normals = m.positions, m.normals
    assert normals is not None  # Mesh computes them when none are given
    if renumber:
        new = first_use_order(faces, len(positions))
        inverse = np.argsort(new)
        positions, normals, faces = positions[inverse], normals[inverse], new[faces]
    mesh = Mesh(positions, faces, normals=normals, material=m.material,
                model_matrix=m.model_matrix, name=m.name)
    return Scene(meshes=[mesh], lights=scene.lights, camera=scene.camera)


def _timed(fn):
    t = time.perf_counter()
    out = fn()
    return out, 1e3 * (time.perf_counter() - t)


def orders(level: int) -> tuple[dict, dict]:
    """({order name: scene}, {order name: reorder ms})."""
    base = sphere_scene(level)
    faces = base.meshes[0].faces
    scenes, cost = {"original": base}, {"original": 0.0}
    scenes["original + fetch"], cost["original + fetch"] = _timed(
        lambda: _with_faces(base, faces, renumber=True))
    opt = meshopt_order(faces, len(base.meshes[0].positions))
    if opt is not None:
        scenes["meshoptimizer"], cost["meshoptimizer"] = _with_faces(base, opt[0]), opt[1]
        scenes["meshoptimizer + fetch"], ms = _timed(lambda: _with_faces(base, opt[0], True))
        cost["meshoptimizer + fetch"] = opt[1] + ms
    shuffled = faces[np.random.default_rng(0).permutation(len(faces))]
    scenes["shuffled"], cost["shuffled"] = _with_faces(base, shuffled), 0.0
    opt = meshopt_order(shuffled, len(base.meshes[0].positions))
    if opt is not None:   # what reordering recovers of a mesh stored in a poor order
        scenes["shuffled → meshoptimizer"] = _with_faces(base, opt[0])
        cost["shuffled → meshoptimizer"] = opt[1]
    return scenes, cost


def measure(level: int, size: int, rounds: int, frames: int) -> list[dict]:
    """One row per order: per-round medians (ms), overall median, ratio to the original
    order, ACMR, reorder cost and pixels that differ from the original order's image."""
    scenes, cost = orders(level)
    renderers = {name: Renderer(size=(size, size)) for name in scenes}
    try:
        images = {n: renderers[n].render(s, dtype="uint8") for n, s in scenes.items()}
        times: dict[str, list[list[float]]] = {n: [[] for _ in range(rounds)] for n in scenes}
        for k in range(rounds):
            for _ in range(frames):
                for name, scene in scenes.items():
                    t = time.perf_counter()
                    renderers[name].render(scene, dtype="uint8")
                    times[name][k].append(1e3 * (time.perf_counter() - t))
    finally:
        for r in renderers.values():
            r.close()
    ref = images["original"]
    rows = []
    for name, scene in scenes.items():
        img = images[name]
        differ = np.any(img.color != ref.color, axis=-1) | (img.mask != ref.mask)
        per_round = [Timing(t) for t in times[name]]
        ratios = [r / Timing(o) for r, o in zip(per_round, times["original"], strict=True)]
        faces = scene.meshes[0].faces
        rows.append({"order": name, "size": size, "triangles": len(faces), "rounds": per_round,
                     "ms": Timing(sum(times[name], [])), "ratio": float(np.median(ratios)),
                     "acmr": fifo_acmr(faces), "vsplit": vsplit_acmr(faces),
                     "reorder_ms": cost[name], "pixels_differ": int(differ.sum())})
    return rows


def record(row: dict) -> dict:
    """A row of :func:`measure` as plain values (the JSON and CSV of the speed report)."""
    return {"size": row["size"], "order": row["order"], "triangles": row["triangles"],
            "fifo32_acmr": row["acmr"], "vsplit_acmr": row["vsplit"],
            "reorder_ms": row["reorder_ms"], "ms": float(row["ms"]), "ratio": row["ratio"],
            "pixels_differ": row["pixels_differ"]}


def lines(rows: list[dict]) -> list[str]:
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    out = [f"## Vertex-cache ordering ({rows[0]['triangles']:,}-triangle icosphere, 8-bit "
           "frames, Phong)", "",
           f"load average {load} ({os.cpu_count()} CPUs); median ms per frame of each round, "
           "orders interleaved frame by frame; / original: median of the per-round ratios; "
           "vertices shaded per triangle: FIFO-32 ACMR and Mesa's vsplit model", "",
           "| size | order | FIFO 32 | vsplit | reorder ms | round medians ms | median ms | "
           "/ original | pixels ≠ original |", "|---:|---|---:|---:|---:|---|---:|---:|---:|"]
    for r in rows:
        rounds = " · ".join(f"{float(t):.1f}" for t in r["rounds"])
        out.append(f"| {r['size']}² | {r['order']} | {r['acmr']:.3f} | {r['vsplit']:.3f} | "
                   f"{r['reorder_ms']:.0f} | {rounds} | {float(r['ms']):.2f} | "
                   f"{r['ratio']:.3f} | {r['pixels_differ']} |")
    return out + [""] + verdict(rows)


def verdict(rows: list[dict]) -> list[str]:
    """What the table says: does a reordering pay (>= 5 % faster at every size, same image)?"""
    out = []
    for name in ("meshoptimizer", "meshoptimizer + fetch", "original + fetch"):
        mine = [r for r in rows if r["order"] == name]
        if not mine:
            continue
        pays = all(r["ratio"] <= 0.95 and r["pixels_differ"] == 0 for r in mine)
        base = {r["size"]: r for r in rows if r["order"] == "original"}
        ratios = ", ".join(f"{r['size']}² {r['ratio']:.2f}×" for r in mine)
        shaded = mine[0]["vsplit"] / base[mine[0]["size"]]["vsplit"]
        out.append(f"* {name}: {ratios} the original order's frame time, shading "
                   f"{shaded:.2f}× its vertices (vsplit model): "
                   + ("pays" if pays else "does not pay (needs ≤ 0.95× at every size)"))
    for r in rows:
        if r["order"] == "shuffled → meshoptimizer":
            shuffled = next(x for x in rows if x["order"] == "shuffled" and x["size"] == r["size"])
            out.append(f"* {r['size']}²: a shuffled order takes {shuffled['ratio']:.2f}× the "
                       f"original's time; meshoptimizer brings it to {r['ratio']:.2f}× in "
                       f"{r['reorder_ms']:.0f} ms")
    if "meshoptimizer" not in {r["order"] for r in rows}:
        out.append("* meshoptimizer is not installed (`pip install meshoptimizer`): its rows "
                   "are missing")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m glshade.bench.vertex_cache",
                                 description=__doc__)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--frames", type=int, default=10, help="frames per order and round")
    ap.add_argument("--level", type=int, default=7, help="icosphere subdivisions (7: 327,680)")
    ap.add_argument("--sizes", default="512,1024")
    ap.add_argument("-o", "--output", help="also write the Markdown section to this file")
    args = ap.parse_args(argv)
    rows = []
    for size in (int(s) for s in args.sizes.split(",")):
        rows += measure(args.level, size, args.rounds, args.frames)
    text = "\n".join(lines(rows)) + "\n"
    print(text, end="")
    if args.output:
        from pathlib import Path

        Path(args.output).write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

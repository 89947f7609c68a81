"""The accuracy-vs-time sweep: tessellated GL renders against ray-cast ground truth.

A :class:`Grid` is a cartesian product of meshes (surface, family, tessellation level),
shadings, specular models, shininess values and square image sizes.  Per point: triangle
count, edge length and edge angles, warm frame times (median; draw and readback apart; GL
timer query around the whole frame where the driver reports it), the NumPy reference's time
for the same frame, and the error metrics of :mod:`glshade.accuracy.metrics`.
"""
from __future__ import annotations

import statistics
import time
import warnings
from dataclasses import dataclass

import numpy as np

from glshade.accuracy import metrics as bm
from glshade.accuracy.exact import ExactSurface, cast, shade_hits
from glshade.gl.renderer import Renderer
from glshade.model.camera import Camera
from glshade.model.lights import DirectionalLight
from glshade.model.material import Material
from glshade.model.mesh import MeshWarning
from glshade.model.scene import Scene
from glshade.plan.gouraud_rule import edge_angles
from glshade.reference.renderer import render_reference
from glshade.typing import SpecularModel

HEADLINE = {"model": "phong", "ns": 32.0}
LIGHT_DIRECTION = (-1.0, -1.0, -1.2)     # the way the light travels: from upper right front
MIN_TIMED_MS, MAX_FRAMES = 300.0, 40


def _rot_x(angle: float) -> np.ndarray:
    m = np.eye(4)
    c, s = np.cos(angle), np.sin(angle)
    m[1:3, 1:3] = [[c, -s], [s, c]]
    return m


SURFACES = {
    "sphere": ExactSurface("sphere"),
    "torus": ExactSurface("torus", major=1.0, minor=0.35, model_matrix=_rot_x(1.0)),
    "ellipsoid": ExactSurface("sphere", model_matrix=_rot_x(0.5) @ np.diag([1.1, 0.8, 0.6, 1])),
}


def material(ns: float) -> Material:
    """The sweep material: ka 0.1 (Ia 0.2), kd 0.55, ks 0.4 (accuracy.md's values); peak
    intensity 0.97, so nothing clips."""
    return Material(ambient=0.1, diffuse=0.55, specular=0.4, shininess=ns)


def sweep_scene(mesh, model: SpecularModel) -> Scene:
    """One mesh, one directional light (highlight and terminator both in view)."""
    return Scene(meshes=[mesh], lights=[DirectionalLight(direction=LIGHT_DIRECTION)],
                 camera=Camera(eye=(0.0, 0.0, 3.5), fov_y=40.0, near=0.5, far=20.0),
                 specular_model=model)


@dataclass(frozen=True)
class Grid:
    """meshes: ((surface, family, level), ...); sizes: square image sizes in pixels."""

    meshes: tuple
    shadings: tuple = ("flat", "gouraud", "phong")
    models: tuple = ("phong", "blinn")
    shininess: tuple = (8.0, 32.0, 128.0)
    sizes: tuple = (512,)

    @property
    def points(self) -> int:
        return (len(self.meshes) * len(self.shadings) * len(self.models) * len(self.shininess)
                * len(self.sizes))


@dataclass
class Options:
    """frames: timed warm frames per point.  flip / reference: "all", "headline" (only the
    ns 32 Phong-model points) or "none".  flip_max_size: no FLIP above this size."""

    frames: int = 7
    flip: str = "headline"
    flip_max_size: int = 512
    reference: str = "headline"
    heatmaps: tuple = ()     # ((surface, family, level, shading, model, ns, size), ...)


def mesh_info(mesh) -> dict:
    """Triangles, vertices, mean world edge length h and edge angles (degrees)."""
    f = mesh.faces
    p = mesh.positions @ mesh.model_matrix[:3, :3].T
    lengths = np.linalg.norm(p[f] - p[np.roll(f, 1, axis=1)], axis=2)
    ang = edge_angles(mesh)
    return {"triangles": int(len(f)), "vertices": int(len(mesh.positions)),
            "edge_len": float(lengths.mean()), "edge_angle_mean": float(ang.mean()),
            "edge_angle_max": float(ang.max())}


class GLTimer:
    """GL_TIME_ELAPSED around a whole ``Renderer.render`` call (draw + readback), in ms;
    ``None`` where the driver has no timer query or reports 0."""

    def __init__(self, renderer):
        self.ctx = renderer.ctx
        try:
            with self.ctx:
                self.query = self.ctx.query(time=True)
        except Exception:
            self.query = None

    def measure(self, call):
        if self.query is None:
            return call(), None
        with self.ctx:
            self.query.mglo.begin()
        result = call()
        with self.ctx:       # render() leaves no context current: end in ours again
            self.query.mglo.end()
            ns = self.query.elapsed
        return result, (ns / 1e6 if 0 < ns < 2 ** 32 - 1 else None)


def time_frames(renderer, timer, scene, shading, frames):
    """(last frame, timing dict): one warm-up render (compile + upload), then at least
    ``frames`` timed frames, more (up to 40) until 300 ms were timed: cheap points get
    medians that a burst of load on this shared machine cannot move."""
    t = time.perf_counter()
    renderer.render(scene, shading, depth=False)
    first = 1e3 * (time.perf_counter() - t)
    walls: list[float] = []
    draws: list[float] = []
    reads: list[float] = []
    gls: list[float] = []
    while len(walls) < frames or (sum(walls) < MIN_TIMED_MS and len(walls) < MAX_FRAMES):
        t = time.perf_counter()
        frame, gl_ms = timer.measure(lambda: renderer.render(scene, shading, depth=False))
        walls.append(1e3 * (time.perf_counter() - t))
        draws.append(frame.timings.get("draw_ms", float("nan")))
        reads.append(frame.timings.get("readback_ms", float("nan")))
        if gl_ms is not None:
            gls.append(gl_ms)
    return frame, {"first_ms": first, "frame_ms": statistics.median(walls),
                   "draw_ms": statistics.median(draws), "readback_ms": statistics.median(reads),
                   "gl_timer_ms": statistics.median(gls) if gls else None}


def _wanted(policy: str, model: str, ns: float) -> bool:
    return policy == "all" or (policy == "headline" and model == HEADLINE["model"]
                               and ns == HEADLINE["ns"])


def run_grid(grid: Grid, opts: Options, progress=None, heatmaps=None) -> list[dict]:
    """Rows (one dict per point) of ``grid``; ``progress`` is called once per point;
    ``heatmaps`` (dict) receives the error maps of the points named in ``opts.heatmaps``."""
    rows: list[dict] = []
    for size in grid.sizes:
        with Renderer(size=(size, size)) as renderer:
            timer = GLTimer(renderer)
            by_surface: dict = {}
            for spec in grid.meshes:
                by_surface.setdefault(spec[0], []).append(spec)
            for specs in by_surface.values():
                hits = None
                for spec in specs:
                    hits = _run_mesh(renderer, timer, grid, opts, spec, size, hits, rows,
                                     progress, heatmaps)
    return rows


def _run_mesh(renderer, timer, grid, opts, spec, size, hits, rows, progress, heatmaps):
    surface_name, family, level = spec
    surface = SURFACES[surface_name]
    for model in grid.models:
        for ns in grid.shininess:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", MeshWarning)
                mesh = surface.tessellate(family, level, material(ns))
            scene = sweep_scene(mesh, model)
            if hits is None:
                hits = cast(surface, scene.camera, (size, size))
            t = time.perf_counter()
            truth = shade_hits(scene, hits)
            truth_ms = hits.ms + 1e3 * (time.perf_counter() - t)
            info = mesh_info(mesh)
            colors = {}
            for shading in grid.shadings:
                row = {"surface": surface_name, "family": family, "level": level,
                       "shading": shading, "model": model, "ns": ns, "size": size, **info,
                       "truth_ms": truth_ms}
                frame, timing = time_frames(renderer, timer, scene, shading, opts.frames)
                row.update(timing)
                if _wanted(opts.reference, model, ns):
                    row.update(_reference(scene, shading, size, frame))
                flip = _wanted(opts.flip, model, ns) and size <= opts.flip_max_size
                metrics, err = bm.compare(frame, truth, flip=flip)
                row.update(metrics)
                key = (surface_name, family, level, shading, model, ns, size)
                if heatmaps is not None and key in opts.heatmaps:
                    heatmaps[key] = err
                colors[shading] = frame
                rows.append(row)
                if progress:
                    progress(row)
            _gouraud_vs_phong(rows, colors, truth, hits, scene, info)
    return hits


def _reference(scene, shading, size, frame) -> dict:
    """The NumPy reference's time for the same frame, and GL's float error against it
    (interior, snap-ambiguous pixels excluded): the float32 floor of the GL pipeline."""
    ref = render_reference(scene, shading, (size, size), depth=False)
    interior, _ = bm.regions(frame.mask, ref.mask)
    if ref.ambiguous is not None:
        interior &= ~ref.ambiguous
    return {"reference_ms": ref.timings.get("total_ms"),
            "gl_vs_ref_max_f": bm.region_max(frame.color, ref.color, interior)}


def _gouraud_vs_phong(rows, frames, truth, hits, scene, info):
    """Add the Gouraud-vs-Phong float error (same mesh) to the Gouraud row: smooth region and
    terminator band (true |N.L| < sin(max edge angle)), interior pixels of both renders."""
    if "gouraud" not in frames or "phong" not in frames:
        return
    g, p = frames["gouraud"], frames["phong"]
    interior, _ = bm.regions(g.mask & p.mask, truth.mask)
    L = -np.asarray(LIGHT_DIRECTION) / np.linalg.norm(LIGHT_DIRECTION)
    nl = np.abs(hits.N @ L).reshape(interior.shape)
    band = nl < np.sin(np.radians(info["edge_angle_max"]))
    row = next(r for r in reversed(rows) if r["shading"] == "gouraud")
    row["gp_smooth_max_f"] = bm.region_max(g.color, p.color, interior & ~band)
    row["gp_terminator_max_f"] = bm.region_max(g.color, p.color, interior & band)
    row["gp_max"] = int(bm.level_error(g.color, p.color)[interior].max()) \
        if interior.any() else None


def retime_interleaved(rows, rounds: int = 12) -> None:
    """Time the given rows again, round-robin (one frame of each per round) in one renderer
    per size, so that load bursts hit every configuration alike; the median replaces
    ``frame_ms`` (the sweep's own median is kept as ``frame_ms_sweep``)."""
    for size in sorted({r["size"] for r in rows}):
        chosen = [r for r in rows if r["size"] == size]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", MeshWarning)
            scenes = [sweep_scene(SURFACES[r["surface"]].tessellate(
                r["family"], r["level"], material(r["ns"])), r["model"]) for r in chosen]
        times: list[list[float]] = [[] for _ in chosen]
        with Renderer(size=(size, size)) as renderer:
            for scene, r in zip(scenes, chosen, strict=True):
                renderer.render(scene, r["shading"], depth=False)      # compile + upload
            for _ in range(rounds):
                for i, (scene, r) in enumerate(zip(scenes, chosen, strict=True)):
                    t = time.perf_counter()
                    renderer.render(scene, r["shading"], depth=False)
                    times[i].append(1e3 * (time.perf_counter() - t))
        for r, ms in zip(chosen, times, strict=True):
            r["frame_ms_sweep"] = r["frame_ms"]
            r["frame_ms"] = statistics.median(ms)
            r["retimed"] = "interleaved"

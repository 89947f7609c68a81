"""``python -m glshade.bench`` (``glshade bench speed``): where a frame's time goes.

Sections, all measured in one run on this machine: first-frame cost; glshade against raw
moderngl doing the same draw and readback (the floor); the specialised program against the
general one (every feature compiled in, 8 lights per type) on scenes missing features; cost
against triangles, pixels and lights; reversed-Z against standard depth; the NumPy reference's
time for the same frames.
Wall-clock medians of warm frames; A/B pairs are interleaved frame by frame so the machine's
noise hits both alike.  ``--quick`` shrinks every sweep.
"""
from __future__ import annotations

import time
from typing import Any

import numpy as np

from glshade.bench.raw import RawPhong
from glshade.bench.writer import Timing
from glshade.gl.renderer import Renderer
from glshade.model.camera import Camera
from glshade.model.lights import DirectionalLight, PointLight
from glshade.model.material import Material
from glshade.model.primitives import icosphere
from glshade.model.scene import Scene
from glshade.pixeldiff import diff
from glshade.reference.renderer import render_reference

LEVEL_TRIANGLES = {3: 1280, 5: 20480, 6: 81920, 7: 327680, 8: 1310720}


def sphere_scene(level: int, lights=None, material=None) -> Scene:
    """An icosphere filling ~40 % of the frame, one attenuated point light by default."""
    mat = material or Material(specular=(0.4,) * 3, shininess=32.0)
    lights = lights or [PointLight(position=(2, 2, 3), attenuation=(1, 0.05, 0.01))]
    return Scene(meshes=[icosphere(level, material=mat)], lights=lights,
                 camera=Camera(eye=(0, 0, 3.2)))


def _median_ms(fn, frames: int) -> Timing:
    """The median ms of ``frames`` calls (a :class:`Timing`: min, max and count ride along)."""
    times = []
    for _ in range(frames):
        t = time.perf_counter()
        fn()
        times.append(1e3 * (time.perf_counter() - t))
    return Timing(times)


def _ab(fa, fb, frames: int) -> tuple[Timing, Timing]:
    """Medians of two interleaved workloads (ms, as :class:`Timing`)."""
    ta: list[float] = []
    tb: list[float] = []
    for _ in range(frames):
        for fn, out in ((fa, ta), (fb, tb)):
            t = time.perf_counter()
            fn()
            out.append(1e3 * (time.perf_counter() - t))
    return Timing(ta), Timing(tb)


def first_frame(size: int) -> dict:
    t = time.perf_counter()
    r = Renderer(size=(size, size))
    context_ms = 1e3 * (time.perf_counter() - t)
    scene = sphere_scene(5)
    first = _median_ms(lambda: r.render(scene), 1)
    steady = _median_ms(lambda: r.render(scene), 10)
    r.close()
    return {"context_ms": context_ms, "compile_upload_ms": first - steady, "steady_ms": steady}


def versus_raw(levels, sizes, frames: int) -> list[dict]:
    rows = []
    for size in sizes:
        with Renderer(size=(size, size)) as r:
            for level in levels:
                scene = sphere_scene(level)
                with r.ctx as ctx:
                    raw = RawPhong(ctx, scene, (size, size))
                    raw.frame()
                    raw_img = raw.frame()[::-1, :, :3].copy()
                r.render(scene)
                check = diff(r.render(scene).color, raw_img).interior.max

                def raw_frame(raw=raw):
                    with r.ctx:
                        raw.frame()

                ours, floor = _ab(lambda scene=scene: r.render(scene), raw_frame, frames)
                with r.ctx:
                    raw.release()
                rows.append({"size": size, "triangles": LEVEL_TRIANGLES[level], "glshade_ms": ours,
                             "raw_ms": floor, "ratio": ours / floor, "max_levels_vs_raw": check})
    return rows


def specialised_vs_general(levels, sizes, frames: int) -> list[dict]:
    cases: dict[str, dict[str, Any]] = {
        "diffuse only": dict(material=Material(specular=0.0)),
        "one directional light": dict(lights=[DirectionalLight(direction=(-1, -1, -1))]),
        "no attenuation": dict(lights=[PointLight(position=(2, 2, 3))]),
    }
    rows = []
    for size in sizes:
        with Renderer(size=(size, size)) as r:
            for level in levels:
                for name, kw in cases.items():
                    scene = sphere_scene(level, **kw)
                    r.render(scene), r.render(scene, specialize=False)
                    s, g = _ab(lambda scene=scene: r.render(scene),
                               lambda scene=scene: r.render(scene, specialize=False), frames)
                    rows.append({"case": name, "size": size, "triangles": LEVEL_TRIANGLES[level],
                                 "specialised_ms": s, "general_ms": g, "speedup": g / s})
    return rows


def scaling(levels, sizes, light_counts, frames: int) -> dict:
    out: dict[str, list[tuple[Any, Timing]]] = {"triangles": [], "pixels": [], "lights": []}
    with Renderer(size=(512, 512)) as r:
        for level in levels:
            scene = sphere_scene(level)
            r.render(scene)
            out["triangles"].append((LEVEL_TRIANGLES[level], _median_ms(
                lambda scene=scene: r.render(scene), frames)))
        for n in light_counts:
            rng = np.random.default_rng(n)
            lights = [PointLight(position=tuple(rng.uniform(-3, 3, 2)) + (3.0,),
                                 intensity=1.0 / n, attenuation=(1, 0.05, 0.01)) for _ in range(n)]
            scene = sphere_scene(5, lights=lights)
            r.render(scene)
            out["lights"].append((n, _median_ms(lambda scene=scene: r.render(scene), frames)))
    for size in sizes:
        with Renderer(size=(size, size)) as r:
            scene = sphere_scene(5)
            r.render(scene)
            out["pixels"].append((size * size, _median_ms(lambda scene=scene: r.render(scene),
                                                          frames)))
    return out


def reversed_z_cost(levels, sizes, frames: int) -> list[dict]:
    """Reversed-Z (float32 depth, clip control, ``greater``) against standard 24-bit depth:
    the same sphere and camera but for ``Camera.depth``, interleaved frame by frame, colour only
    and with ``depth=True`` (the depth readback); the two images must be the same."""
    from dataclasses import replace

    rows = []
    for size in sizes:
        with Renderer(size=(size, size)) as r:
            for level in levels:
                std = sphere_scene(level)
                rev = std.replace(camera=replace(std.camera, depth="reversed"))
                same = diff(r.render(std), r.render(rev), srgb=False).interior.max
                a, b = _ab(lambda std=std: r.render(std), lambda rev=rev: r.render(rev), frames)
                da, db = _ab(lambda std=std: r.render(std, depth=True).depth,
                             lambda rev=rev: r.render(rev, depth=True).depth, frames)
                rows.append({"size": size, "triangles": LEVEL_TRIANGLES[level],
                             "standard_ms": a, "reversed_ms": b, "ratio": b / a,
                             "standard_depth_ms": da, "reversed_depth_ms": db,
                             "depth_ratio": db / da, "max_levels": same})
    return rows


def reference_cost(levels, size: int) -> list[dict]:
    rows = []
    with Renderer(size=(size, size)) as r:
        for level in levels:
            scene = sphere_scene(level)
            r.render(scene)
            gl = _median_ms(lambda scene=scene: r.render(scene), 10)
            t = time.perf_counter()
            render_reference(scene, "phong", (size, size))
            ref = 1e3 * (time.perf_counter() - t)
            rows.append({"triangles": LEVEL_TRIANGLES[level], "size": size, "gl_ms": gl,
                         "reference_ms": ref, "ratio": ref / gl})
    return rows

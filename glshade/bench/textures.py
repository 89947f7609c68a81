"""``python -m glshade.bench.textures``: what texture maps cost and how closely GL (llvmpipe)
matches the reference with them.

* speed: a sphere (icosphere, spherical texture coordinates) with a 1024x1024 sRGB diffuse
  map, nearest / bilinear / trilinear, against the same sphere untextured; one Renderer per
  variant (each keeps its cached plan), frames interleaved variant by variant, in ``rounds``
  rounds: a median per round, the ratio the median of the per-round ratios;
* accuracy: GL against the reference with diffuse, specular, emissive (sRGB) and normal
  (linear) maps on a UV sphere, every filter x flat / Gouraud / Phong: interior max and the
  share of pixels over 1 level, coverage mismatches.
"""
from __future__ import annotations

import argparse
import os
import time

import numpy as np

from glshade.bench.writer import Timing
from glshade.gl.renderer import Renderer
from glshade.model.camera import Camera
from glshade.model.lights import PointLight
from glshade.model.material import Material
from glshade.model.mesh import Mesh
from glshade.model.primitives import icosphere
from glshade.model.scene import Scene
from glshade.model.texture import FILTERS, Filter, Texture
from glshade.reference.renderer import render_reference
from glshade.typing import ShadingChoice

SHADINGS: tuple[ShadingChoice, ...] = ("flat", "gouraud", "phong")


def spherical_uvs(positions: np.ndarray) -> np.ndarray:
    """(N, 2) (longitude, colatitude) texture coordinates of points on a unit sphere."""
    p = positions / np.linalg.norm(positions, axis=1, keepdims=True)
    return np.stack([np.arctan2(p[:, 1], p[:, 0]) / (2 * np.pi) + 0.5,
                     np.arccos(np.clip(p[:, 2], -1, 1)) / np.pi], axis=1)


def random_texels(size: int, seed: int = 0) -> np.ndarray:
    """(size, size, 3) uint8 random texels (every texel differs from its neighbours)."""
    return np.random.default_rng(seed).integers(0, 256, (size, size, 3), dtype=np.uint8)


def speed_scenes(level: int, texels: int) -> dict[str, Scene]:
    """{variant: scene}: the untextured sphere and one per filter with a ``texels``² map."""
    base = icosphere(level)
    uvs = spherical_uvs(base.positions)
    image = random_texels(texels)
    light = [PointLight(position=(2, 2, 3), attenuation=(1, 0.05, 0.01))]
    out = {}
    maps: list[tuple[str, Texture | None]] = [("untextured", None)]
    maps += [(f, Texture(image, filter=f, name=f"{texels}² random")) for f in FILTERS]
    for name, texture in maps:
        mesh = Mesh(base.positions, base.faces, normals=base.normals, uvs=uvs,
                    material=Material(specular=0.4, shininess=32.0, diffuse_map=texture),
                    name=name)
        out[name] = Scene(meshes=[mesh], lights=light, camera=Camera(eye=(0, 0, 3.2)))
    return out


def measure_speed(size: int, rounds: int, frames: int, level: int = 6,
                  texels: int = 1024) -> list[dict]:
    """One row per variant and shading: per-round medians, median ms, ratio to untextured."""
    scenes = speed_scenes(level, texels)
    rows = []
    shadings: tuple[ShadingChoice, ...] = ("gouraud", "phong")
    for shading in shadings:
        renderers = {name: Renderer(size=(size, size)) for name in scenes}
        try:
            for name, scene in scenes.items():
                renderers[name].render(scene, shading, dtype="uint8")   # compile, upload
            times: dict[str, list[list[float]]] = {n: [[] for _ in range(rounds)]
                                                   for n in scenes}
            for k in range(rounds):
                for _ in range(frames):
                    for name, scene in scenes.items():
                        t = time.perf_counter()
                        renderers[name].render(scene, shading, dtype="uint8")
                        times[name][k].append(1e3 * (time.perf_counter() - t))
        finally:
            for r in renderers.values():
                r.close()
        for name in scenes:
            per_round = [Timing(t) for t in times[name]]
            ratios = [Timing(a) / Timing(b) for a, b in zip(times[name], times["untextured"],
                                                            strict=True)]
            rows.append({"size": size, "shading": shading, "variant": name,
                         "rounds": per_round, "ms": Timing(sum(times[name], [])),
                         "ratio": float(np.median(ratios))})
    return rows


def accuracy_scene(filter: Filter, sections: int = 24) -> Scene:
    """A UV sphere with every map (``filter``) and one point light."""
    from glshade.model.primitives import uv_sphere

    sphere = uv_sphere(sections, sections)
    rng = np.random.default_rng(3)
    n = rng.normal(size=(32, 32, 3)) * 0.4
    n[..., 2] = 1.0
    n /= np.linalg.norm(n, axis=2, keepdims=True)
    normal = np.rint((n * 0.5 + 0.5) * 255).astype(np.uint8)
    f = filter
    material = Material(
        diffuse_map=Texture(random_texels(32, 0), filter=f),
        specular_map=Texture(random_texels(32, 1), filter=f),
        emissive_map=Texture(random_texels(32, 2), filter=f),
        normal_map=Texture(normal, colorspace="linear", filter=f),
        emissive=0.2, diffuse=0.6, ambient=0.1, specular=0.5, shininess=20.0)
    mesh = Mesh(sphere.positions, sphere.faces, normals=sphere.normals,
                uvs=spherical_uvs(sphere.positions), material=material, name="sphere")
    return Scene(meshes=[mesh], lights=[PointLight(position=(1.5, 1.0, 3.0))])


def measure_accuracy(size: int) -> list[dict]:
    """One row per filter and shading: interior max |GL - reference| (8-bit levels), share
    of interior pixels over 1 level, coverage mismatches, ambiguous pixels."""
    rows = []
    with Renderer(size=(size, size)) as gl:
        for f in FILTERS:
            scene = accuracy_scene(f)
            for shading in SHADINGS:
                ref = render_reference(scene, shading, size)
                frame = gl.render(scene, shading)
                ambiguous = np.zeros_like(ref.mask) if ref.ambiguous is None else ref.ambiguous
                inner = ref.mask & ~ambiguous
                d = (np.abs(frame.color - ref.color) * 255).max(axis=-1)[inner]
                rows.append({"size": size, "filter": f, "shading": shading,
                             "max": float(d.max()), "over_1": float((d > 1).mean()),
                             "coverage": int((frame.mask != ref.mask).sum()),
                             "ambiguous": int(ambiguous.sum())})
    return rows


def lines(speed: list[dict], accuracy: list[dict]) -> list[str]:
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    out = ["## Texture maps", "",
           f"load average {load} ({os.cpu_count()} CPUs); 8-bit frames of an icosphere "
           "(spherical texture coordinates) with a 1024² sRGB diffuse map, one point light; "
           "median ms per frame of each round, variants interleaved frame by frame; "
           "/ untextured: median of the per-round ratios", "",
           "| size | shading | variant | round medians ms | median ms | / untextured |",
           "|---:|---|---|---|---:|---:|"]
    for r in speed:
        rounds = " · ".join(f"{float(t):.1f}" for t in r["rounds"])
        out.append(f"| {r['size']}² | {r['shading']} | {r['variant']} | {rounds} | "
                   f"{float(r['ms']):.2f} | {r['ratio']:.3f} |")
    out += ["", "GL (llvmpipe) against the reference, diffuse + specular + emissive + normal "
            "maps on a UV sphere (levels: 8-bit, interior = covered and not ambiguous):", "",
            "| size | filter | shading | interior max | > 1 level | coverage ≠ | ambiguous |",
            "|---:|---|---|---:|---:|---:|---:|"]
    for r in accuracy:
        out.append(f"| {r['size']}² | {r['filter']} | {r['shading']} | {r['max']:.2f} | "
                   f"{100 * r['over_1']:.2f} % | {r['coverage']} | {r['ambiguous']} |")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m glshade.bench.textures", description=__doc__)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--frames", type=int, default=10, help="frames per variant and round")
    ap.add_argument("--level", type=int, default=6, help="icosphere subdivisions (6: 81,920)")
    ap.add_argument("--sizes", default="512,1024")
    ap.add_argument("--accuracy-size", type=int, default=128)
    ap.add_argument("-o", "--output", help="also write the Markdown section to this file")
    args = ap.parse_args(argv)
    speed = []
    for size in (int(s) for s in args.sizes.split(",")):
        speed += measure_speed(size, args.rounds, args.frames, args.level)
    text = "\n".join(lines(speed, measure_accuracy(args.accuracy_size))) + "\n"
    print(text, end="")
    if args.output:
        from pathlib import Path

        Path(args.output).write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

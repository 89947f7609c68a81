"""``python -m glshade.compare.demo``: render the built-in scene with each shading into ``out/``,
and the Gouraud-vs-Phong comparison panel of ``glshade compare`` (``out/compare.png``).

The scene is chosen to make the lesson visible: a coarse sphere (320 faces) with a tight
highlight whose peak falls inside a triangle -- Phong shows it, Gouraud smears it out.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from glshade.frame import Frame, atomic_write, pil_png, quantize
from glshade.gl.renderer import Renderer
from glshade.io.heatmap import with_colour_bar
from glshade.model.camera import Camera
from glshade.model.lights import DirectionalLight, Light, PointLight
from glshade.model.material import Material
from glshade.model.primitives import icosphere, torus
from glshade.model.scene import Scene
from glshade.pixeldiff import DiffReport, diff, heat_rgb
from glshade.plan.transforms import translation


def default_scene() -> Scene:
    """A low-poly sphere and a torus, two lights, a tight Phong highlight."""
    sphere = icosphere(2, material=Material(ambient=(0.9, 0.25, 0.2), diffuse=(0.75, 0.2, 0.15),
                                            specular=(0.8,) * 3, shininess=60.0),
                       model_matrix=translation((-0.55, 0.0, 0.0)))
    ring = torus(0.55, 0.2, 32, 16, material=Material(ambient=(0.2, 0.3, 0.9),
                                                      diffuse=(0.2, 0.35, 0.8),
                                                      specular=(0.6,) * 3, shininess=40.0),
                 model_matrix=translation((1.05, 0.0, -0.3)) @ _rot_x(1.1))
    lights: list[Light] = [PointLight(position=(1.5, 2.0, 4.0), intensity=(1.0,) * 3,
                         attenuation=(1.0, 0.0, 0.01)),
              DirectionalLight(direction=(0.5, -0.3, -1.0), intensity=(0.25,) * 3)]
    return Scene(meshes=[sphere, ring], lights=lights, ambient=(0.08,) * 3,
                 camera=Camera(eye=(0.1, 0.5, 5.2), target=(0.1, 0.0, 0.0), fov_y=40.0),
                 background=(0.02, 0.02, 0.025))


def _rot_x(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    m = np.eye(4)
    m[1:3, 1:3] = [[c, -s], [s, c]]
    return m


def side_by_side(frames: list[Frame], report: DiffReport, srgb: bool) -> np.ndarray:
    """(H', W', 3) uint8: the frames, then the heat-map of ``report`` with its colour bar,
    tick labels and unit -- exactly the picture ``report.heatmap()`` (and ``glshade diff
    --heatmap``) writes -- separated by 4 px gaps, on white below the shorter ones."""
    heat = heat_rgb(report.error, int(report.error.max()), report.mask_a & ~report.mask_b,
                    report.mask_b & ~report.mask_a)
    panels = [quantize(f.color, srgb=srgb) for f in frames]
    panels.append(with_colour_bar(heat, int(report.error.max()), f"{report.levels} levels"))
    h = max(p.shape[0] for p in panels)
    row: list[np.ndarray] = []
    for p in panels:
        if row:
            row.append(np.full((h, 4, 3), 255, np.uint8))
        row.append(np.concatenate([p, np.full((h - p.shape[0],) + p.shape[1:], 255, np.uint8)]))
    return np.concatenate(row, axis=1)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m glshade.compare.demo", description=__doc__)
    ap.add_argument("--out", default="out", help="output folder (created)")
    ap.add_argument("--size", type=int, default=512, help="image width and height in pixels")
    ap.add_argument("--linear", action="store_true", help="write linear instead of sRGB PNGs")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    scene = default_scene()
    srgb = not args.linear
    frames = {}
    with Renderer(size=(args.size, args.size)) as r:
        print(f"glshade demo on {r.info['GL_RENDERER']}, "
              f"{sum(m.triangle_count for m in scene.meshes)} triangles")
        for shading in ("flat", "gouraud", "phong"):
            r.render(scene, shading)  # warm-up: compile and upload
            t = time.perf_counter()
            frames[shading] = r.render(scene, shading)
            ms = 1e3 * (time.perf_counter() - t)
            path = frames[shading].save(out / f"{shading}.png", srgb=srgb)
            print(f"  {shading:8s} {ms:6.1f} ms/frame -> {path}")
    report = diff(frames["gouraud"], frames["phong"], srgb=srgb)
    heat_path = report.heatmap(out / "gouraud_vs_phong_diff.png")   # with its colour bar
    from PIL import Image

    panel = side_by_side([frames["flat"], frames["gouraud"], frames["phong"]], report, srgb)
    atomic_write(out / "side_by_side.png",
                 lambda f: Image.fromarray(panel).save(f, **pil_png(srgb)))
    w = report.worst
    print(f"  |Gouraud - Phong|: {report.figure()}; largest at (row {w.get('row')}, "
          f"col {w.get('col')}) -> {heat_path}")
    print(f"  side by side (flat | gouraud | phong | difference) -> {out / 'side_by_side.png'}")
    write_comparison(out / "compare.png", srgb)
    return 0


def write_comparison(path: Path, srgb: bool) -> None:
    """``glshade compare --reference`` on the built-in coarse / fine sphere pair."""
    from glshade.compare import shading as compare
    from glshade.io.scenefile import load_scene

    sf = load_scene(compare.DEFAULT_SCENE)
    c = compare.run(sf.scene, sf.size, reference=True, srgb=srgb)
    compare.write_panel(c, path, srgb=srgb, title=f"Gouraud vs Phong: {sf.path.name}")
    print("\n" + compare.summary(c))
    print(f"  comparison panel (glshade compare --reference) -> {path}")


if __name__ == "__main__":
    sys.exit(main())

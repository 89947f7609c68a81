"""``python -m glshade.bench.brdf_report --out docs/brdf``: docs/brdf/arbitrary.md:
checks, SH truncation, rays/s, frame-time cost (glshade/bench/brdf_numbers.py), lobe plots of
simulated BRDFs beside their closed forms (glshade/brdf/fileplot.py), and a rendered
comparison panel (Phong, Cook-Torrance, simulated velvet, simulated brushed metal with
tangents, a MERL-format table; Gouraud and Phong, GL, each checked against the reference)."""
from __future__ import annotations

import argparse
import dataclasses
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from glshade.bench import brdf_numbers as B
from glshade.bench.brdf_text import markdown
from glshade.brdf import gonio, micro, models, read_merl, write_merl
from glshade.brdf.fileplot import plot_file
from glshade.brdf.merl import tabulate
from glshade.compare.panel import Cell, write_panel_png
from glshade.gl.renderer import Renderer
from glshade.model.camera import Camera
from glshade.model.lights import PointLight
from glshade.model.material import Material
from glshade.model.primitives import icosphere
from glshade.model.scene import Scene
from glshade.pixeldiff import diff
from glshade.reference.renderer import render_reference

LOBES = {"lambert": (micro.LambertPlane(0.7), 6),
         "beckmann-single": (micro.BeckmannMicrosurface(0.4, "single"), 8),
         "v-grooves-multi": (micro.VGrooves(0.4, "multi"), 8),
         "brushed-metal": (micro.BrushedMetal(depth=0.5), 8),
         "velvet": (micro.Velvet(), 8)}
BRUSHED = micro.BrushedMetal(depth=0.25, reflectance=0.9, jitter=0.8)
BRUSH_AXIS = (0.05, 1.0, 0.02)      # brushed along y (tilted off the icosphere's vertices)


def lobe_plots(out: Path, rays: int) -> list[str]:
    """Simulate each LOBES surface, save it, plot it; returns the PNG names."""
    names = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, (geo, L) in LOBES.items():
            path = Path(tmp) / f"{name}.npz"
            gonio.simulate(geo, L=L, rays=rays, seed=5).save(path)
            names.append(plot_file(path, out / f"lobe-{name}.png").name)
    return names


def merl_ct(wi, wo):
    """A tinted Cook-Torrance for the MERL-format table: kd per channel, m = 0.15."""
    kd = (0.45, 0.22, 0.08)
    return np.stack([models.cook_torrance(wi, wo, kd=k, ks=0.55, m=0.15) for k in kd], -1)


def panel_materials(tmp: Path, rays: int):
    """[(title, scene material, specular model, tangent axis or None)] of the panel."""
    write_merl(tmp / "ct.binary", tabulate(merl_ct))
    velvet = gonio.simulate(micro.Velvet(), L=8, rays=rays, seed=8)
    brushed = gonio.simulate(BRUSHED, L=12, rays=rays, seed=7)
    base: dict[str, Any] = dict(ambient=0.08, diffuse=(0.5, 0.25, 0.1), specular=0.5)
    return [("Phong ns=32", Material(shininess=32, **base), "phong", None),
            ("Cook-Torrance m=0.2", Material(roughness=0.2, **base), "cook-torrance", None),
            ("simulated velvet (L=8)", Material(ambient=0.08, brdf=velvet), "phong", None),
            ("simulated brushed metal (L=12, tangents)",
             Material(ambient=0.08, brdf=brushed.anisotropic_table()), "phong", BRUSH_AXIS),
            ("MERL-format table (CT m=0.15)",
             Material(ambient=0.08, brdf=read_merl(tmp / "ct.binary")), "phong", None)]


def comparison_panel(out: Path, rays: int, size=256) -> list[str]:
    """Write panel.png; returns one GL-vs-reference line per cell."""
    mesh = icosphere(3)
    light = [PointLight(position=(2.0, 2.5, 3.0), intensity=1.2, attenuation=(1, 0, 0))]
    cam = Camera(eye=(0, 0, 3.3), target=(0, 0, 0), fov_y=40)
    rows, lines = [], []
    with tempfile.TemporaryDirectory() as tmp, Renderer(size=(size, size)) as r:
        mats = panel_materials(Path(tmp), rays)
        for shading in ("gouraud", "phong"):
            row = []
            for title, mat, model, axis in mats:
                m = dataclasses.replace(mesh, material=mat)
                scene = Scene(meshes=[m.with_tangents(axis) if axis else m],
                              lights=light, camera=cam, specular_model=model,
                              background=(1, 1, 1))
                gl = r.render(scene, shading)
                d = diff(gl, render_reference(scene, shading, (size, size)))
                check = (f"GL vs reference: interior max {d.interior.max} level(s), "
                         f"{d.interior.at_1} of {d.interior.pixels} px at 1, coverage "
                         f"mismatches {d.coverage_mismatches}")
                lines.append(f"{title}, {shading}: {check}")
                row.append(Cell(f"{title}-{shading}", gl.to_uint8(srgb=True),
                                [title, f"{shading}; vs ref: max {d.interior.max},",
                                 f"{d.interior.at_1} px at 1, cov. {d.coverage_mismatches}"]))
            rows.append(row)
    write_panel_png(rows, ["glshade: five BRDFs, Gouraud (top) and Phong (bottom), ico3 "
                           "(1280 triangles), GL backend, sRGB"], out / "panel.png")
    return lines


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m glshade.bench.brdf_report")
    p.add_argument("--out", default="docs/brdf")
    p.add_argument("--quick", action="store_true", help="fewer rays and frames (smoke run)")
    args = p.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rays = 40_000 if args.quick else 200_000
    load = [os.getloadavg()]
    numbers = {"checks": B.checks(rays=rays), "truncation": B.truncation(),
               "rays": B.rays_per_second(), "l8": B.l8_target(),
               "velvet": B.velvet_signature(40_000 if args.quick else 200_000),
               "frames": B.frame_cost(frames=5 if args.quick else 30)}
    load.append(os.getloadavg())
    lobes = lobe_plots(out, rays)
    panel = comparison_panel(out, rays)
    load.append(os.getloadavg())
    text = markdown(numbers, lobes, panel, load)
    (out / "arbitrary.md").write_text(text, encoding="utf-8")
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

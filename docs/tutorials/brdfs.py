"""Tutorial: BRDFs from micro-geometry and from MERL files (docs/tutorials/brdfs.md)."""
# ruff: noqa: E402  (each step imports what it uses, as the page shows it)
import numpy as np
import tutorial_args
from PIL import Image

FIGURES, SMALL = tutorial_args.parse(__doc__)
SIZE = (128, 128) if SMALL else (320, 320)
RAYS = 20_000 if SMALL else 400_000

# --8<-- [start:simulate]
from glshade.brdf import gonio, micro

# a surface of v-shaped grooves with Beckmann slopes m = 0.4, measured by tracing rays
grooves = gonio.simulate(micro.VGrooves(0.4), L=8, rays=RAYS, seed=1)
print(grooves)                                     # band limit, rays, standard error, albedo
grooves.save("grooves.npz")                        # a scene file can name it: brdf = "grooves.npz"
# --8<-- [end:simulate]

# --8<-- [start:merl]
from glshade.brdf import merl, models

# any BRDF function f(wi, wo) in 1/sr, tabulated at MERL's 90 x 90 x 180 bins and written
# as a MERL .binary file (read_merl reads measured ones the same way)
ct = lambda wi, wo: models.cook_torrance(wi, wo, kd=0.3, ks=0.6, m=0.2)
merl.write_merl("glossy.binary", merl.tabulate(ct))
table = merl.read_merl("glossy.binary")
print(table.values.shape)                          # (3, 90, 90, 180): f per channel, 1/sr
# --8<-- [end:merl]

# --8<-- [start:render]
import glshade as gs


def sphere(material, specular_model="phong"):
    """A sphere of ``material`` under one white light, rendered with Phong shading."""
    scene = gs.Scene(meshes=[gs.icosphere(4, material=material)],
                     lights=[gs.PointLight(position=(2, 2.5, 3), attenuation=(1, 0, 0))],
                     camera=gs.Camera(eye=(0, 0, 3.3), fov_y=40),
                     specular_model=specular_model)
    return gs.render(scene, "phong", size=SIZE)


simulated = sphere(gs.Material(ambient=0.05, brdf=grooves))
measured = sphere(gs.Material(ambient=0.05, brdf=table))
# the closed form the MERL file was made from: the round trip should look the same
analytic = sphere(gs.Material(ambient=0.05, diffuse=0.3, specular=0.6, roughness=0.2),
                  "cook-torrance")
print(gs.diff(measured, analytic, srgb=True).figure())
panel = np.concatenate([f.to_uint8(srgb=True) for f in (simulated, measured, analytic)], axis=1)
Image.fromarray(panel).save(FIGURES / "brdf-spheres.png")
# --8<-- [end:render]

# --8<-- [start:check]
from glshade.brdf.verdict import run_checks

report = run_checks(table, order=16 if SMALL else 64, pairs=2_000 if SMALL else 100_000)
print(report.passed, report.failures())           # reciprocity, albedo <= 1, f >= 0
# --8<-- [end:check]

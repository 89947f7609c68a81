"""Tutorial: a Gouraud-vs-Phong report on your own mesh (tutorials/gouraud-vs-phong-report.md)."""
# ruff: noqa: E402  (each step imports what it uses, as the page shows it)
import shutil

import tutorial_args

FIGURES, SMALL = tutorial_args.parse(__doc__)
SIZE = (160, 120) if SMALL else (480, 360)

# --8<-- [start:mesh]
import trimesh

# your mesh: here a torus made with trimesh and saved as OBJ, 24 x 12 sections (576 faces)
trimesh.creation.torus(1.0, 0.4, major_sections=24, minor_sections=12).export("part.obj")
# --8<-- [end:mesh]

# --8<-- [start:compare]
import glshade as gs

tilt = trimesh.transformations.rotation_matrix(1.0, [1, 0, 0])      # 57 degrees about x
mesh = gs.load_mesh("part.obj", material=gs.preset("red plastic", shininess=64))
scene = gs.Scene(meshes=[mesh.replace(model_matrix=tilt)],
                 lights=[gs.PointLight(position=(2, 3, 4), attenuation=(1, 0, 0)),
                         gs.DirectionalLight(direction=(1, 0.5, -1), intensity=0.25)])
gouraud = gs.render(scene, "gouraud", size=SIZE)   # no camera: fitted to the mesh
phong = gs.render(scene, "phong", size=SIZE)
report = gs.diff(gouraud, phong, srgb=True)        # in the sRGB levels a viewer sees
print(report.figure())
gouraud.save(FIGURES / "report-gouraud.png")
phong.save(FIGURES / "report-phong.png")
report.heatmap(FIGURES / "report-diff.png")
# --8<-- [end:compare]

# --8<-- [start:study]
from glshade.study import study

result = study("part.obj", "study", levels=(0, 1) if SMALL else (0, 1, 2, 3),
               shininess=(16, 64) if SMALL else (8, 32, 128), size=SIZE,
               repeats=1 if SMALL else 3, reference=not SMALL)
for row in result.rows:
    print(f"level {row.level}  ns {row.shininess:4g}  {row.triangles:6d} triangles  "
          f"max |G - P| {row.max:3d} levels  Gouraud {row.gouraud_ms:6.2f} ms")
shutil.copy("study/error_vs_refinement.png", FIGURES / "report-refinement.png")
# --8<-- [end:study]

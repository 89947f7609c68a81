"""Aggregate GL-vs-reference accuracy over the test matrix
(tests/reference/test_gl_vs_reference.py).

Usage: .venv/bin/python scripts/accuracy_report.py > docs/accuracy.md
Prints a Markdown table per shading: renders, interior / silhouette pixels, pixels at 1 and
>= 2 levels, coverage mismatches, worst float error against the float64 reference.
"""
import itertools
import sys
from collections import defaultdict
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import helpers

import glshade as gs

SHADINGS = ("flat", "gouraud", "phong")
MODELS = ("phong", "blinn")
LIGHTS = ("point", "directional", "spot", "mixed16")
MESHES = ("ico1", "ico3", "ico5", "cube", "torus", "file")
PROJECTIONS = ("perspective", "orthographic")


def main() -> None:
    rows = defaultdict(lambda: defaultdict(float))
    with gs.Renderer(size=(256, 256)) as r:
        info = r.info
        for shading, model, lights, mesh, proj in itertools.product(
                SHADINGS, MODELS, LIGHTS, MESHES, PROJECTIONS):
            scene = helpers.scene(mesh, lights, proj, model, ns=32.0)
            rep = gs.diff(r.render(scene, shading), gs.render_reference(scene, shading, r.size))
            row = rows[shading]
            row["renders"] += 1
            row["interior"] += rep.interior.pixels
            row["silhouette"] += rep.silhouette.pixels
            row["at1"] += rep.interior.at_1
            row["ge2"] += rep.interior.at_2_or_more + rep.silhouette.at_2_or_more
            row["sil1"] += rep.silhouette.at_1
            row["cov"] += rep.coverage_mismatches
            row["fmax"] = max(row["fmax"], rep.float_max_interior or 0.0)
            row["amb"] += rep.ambiguous
            row["amb_cov"] += rep.ambiguous_mismatches
            row["amb_max"] = max(row["amb_max"], rep.ambiguous_max)
    print(f"GL ({info['GL_RENDERER']}, {info['GL_VERSION']}) vs the float64 NumPy reference, "
          f"256x256, ns = 32; {len(MODELS)} specular models x {len(LIGHTS)} light sets x "
          f"{len(MESHES)} meshes x {len(PROJECTIONS)} projections per shading.\n")
    print("| shading | renders | interior px | interior px at 1 level | px at >= 2 levels "
          "| silhouette px at 1 level | coverage mismatches | max float error (interior) "
          "| ambiguous px (coverage flips, max levels) |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for shading, row in rows.items():
        pct = 100 * row["at1"] / max(row["interior"], 1)
        print(f"| {shading} | {int(row['renders'])} | {int(row['interior'])} | "
              f"{int(row['at1'])} ({pct:.4f} %) | {int(row['ge2'])} | "
              f"{int(row['sil1'])} of {int(row['silhouette'])} | {int(row['cov'])} | "
              f"{row['fmax']:.2e} | {int(row['amb'])} ({int(row['amb_cov'])}, "
              f"{int(row['amb_max'])}) |")


if __name__ == "__main__":
    main()

"""Reversed-Z on the whole GL-vs-reference matrix: the 288 scenes of
tests/reference/test_gl_vs_reference.py (3 shadings x 2 specular models x 4 light sets x 6 meshes
x 2 projections) with ``Camera(depth="reversed")``.  For each scene: GL against the reference
to the accuracy targets (the matrix's float bound 3e-5 + 1e-7 ns), coverage identical, and the GL
image bit for bit equal to the same scene's with standard depth.  The test suite runs 18 of
these (tests/gl/test_reversed_z.py); this runs all of them in a few minutes.

Run from the repository root: ``.venv/bin/python scripts/reversed_z_matrix.py``.
"""
import itertools
import os
import sys
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
import helpers

import glshade as gs

NS = 32.0
AXES = (("flat", "gouraud", "phong"), ("phong", "blinn"),
        ("point", "directional", "spot", "mixed16"),
        ("ico1", "ico3", "ico5", "cube", "torus", "file"), ("perspective", "orthographic"))


def check(r, shading, model, lights, mesh, projection) -> tuple[bool, bool, bool, str]:
    """(passed against the reference, coverage identical, image equal to standard's, verdict)."""
    scene = helpers.scene(mesh, lights, projection, model, ns=NS)
    rev = scene.replace(camera=replace(scene.camera, depth="reversed"))
    gl = r.render(rev, shading)
    ref = gs.render_reference(rev, shading, r.size)
    std = r.render(scene, shading)
    rep = gs.diff(gl, ref, tolerance=gs.Tolerance(max_float_error=3e-5 + 1e-7 * NS))
    same = np.array_equal(gl.color, std.color) and np.array_equal(gl.mask, std.mask)
    return rep.passed, np.array_equal(gl.mask, ref.mask), same, rep.verdict()


def main() -> int:
    warnings.simplefilter("ignore")
    rows = []
    with gs.Renderer(size=(256, 256)) as r:
        for case in itertools.product(*AXES):
            rows.append((case, *check(r, *case)))
    passed, coverage, same = (sum(row[i] for row in rows) for i in (1, 2, 3))
    print(f"{len(rows)} scenes with reversed-Z on {r.info['GL_RENDERER']}: GL vs reference "
          f"pass {passed}, coverage identical {coverage}, GL image == standard depth's "
          f"{same} (load average {os.getloadavg()[0]:.1f})")
    for case, ok, cov, eq, verdict in rows:
        if not (ok and cov and eq):
            print(f"  {case}: {verdict}; coverage identical {cov}; same as standard {eq}")
    return 0 if passed == coverage == same == len(rows) else 1


if __name__ == "__main__":
    sys.exit(main())

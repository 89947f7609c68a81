"""Run time against error: the quick accuracy sweep, its invariants, the ray-cast
ground truth, the Gouraud-enough rule and the advisor.  GL tests never skip.

Stated ranges (measured on llvmpipe, 256², icosphere levels 1-5, ns 32, R.V):
* Phong's interior RMSE falls as h^2: fitted slope against edge length in [1.7, 2.3];
* Gouraud's converges at the same order once the triangles are narrower than the highlight:
  local slope between levels 4 and 5 in [1.6, 2.4];
* flat shading is first order: local slopes between levels 3 and 5 in [0.8, 1.3].
"""
import itertools
import json
import math

import numpy as np
import pytest

import glshade as gs
from glshade.accuracy import analysis as an
from glshade.accuracy.exact import ExactSurface, cast, render_exact
from glshade.accuracy.sweep import SURFACES, material, sweep_scene
from glshade.bench import accuracy as bench_accuracy
from glshade.plan import gouraud_rule


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    """The quick sweep through the command-line entry point: (rows, output folder)."""
    out = tmp_path_factory.mktemp("bench")
    assert bench_accuracy.main(["--preset", "quick", "--out", str(out), "--flip", "none",
                                "--no-progress", "--frames", "2", "--retime", "3"]) == 0
    data = json.loads((out / "accuracy.json").read_text())
    return data["rows"], out, data["meta"]


def _series(rows, shading):
    return sorted(an.select(rows, shading=shading, surface="sphere"), key=lambda r: r["level"])


def test_quick_sweep_writes_every_output(quick):
    rows, out, meta = quick
    assert len(rows) == 5 * 4                  # 5 icosphere levels x flat, gouraud, phong, adaptive
    for name in ("accuracy.csv", "accuracy.md", "README-section.md", "headline.png",
                 "pareto.png", "convergence.png"):
        assert (out / name).stat().st_size > 0, name
    assert "llvmpipe" in meta["gl"]["renderer"] or meta["gl"]["renderer"]
    section = (out / "README-section.md").read_text()
    assert "| target (levels) |" in section and "headline.png" in section
    assert all(r.get("retimed") == "interleaved" for r in rows)    # all 20 are headline rows
    for r in rows:
        assert r["frame_ms"] > 0 and r["draw_ms"] > 0 and r["readback_ms"] >= 0
        assert r["reference_ms"] > 0 and r["interior_px"] > 10_000


def test_adaptive_is_within_a_level_of_phong_against_ground_truth(quick):
    """|adaptive - truth| <= |adaptive - phong| + |phong - truth| <= 1 + phong's error."""
    rows, _, _ = quick
    for a, p in zip(_series(rows, "adaptive"), _series(rows, "phong"), strict=True):
        assert a["level"] == p["level"] and a["max_f"] <= p["max_f"] + 1.0


def test_error_decreases_with_tessellation(quick):
    """RMSE and max fall level by level; flat's max only once a face is narrower than the
    highlight (level 3 on: at levels 2 and 3 one face colour spans the whole highlight)."""
    rows, _, _ = quick
    for shading in ("flat", "gouraud", "phong"):
        s = _series(rows, shading)
        for metric in ("rmse_f", "max_f", "rmse"):
            values = [r[metric] for r in s if metric != "max_f" or shading != "flat"
                      or r["level"] >= 3]
            assert all(a > b for a, b in itertools.pairwise(values)), (shading, metric, values)


def test_phong_beats_gouraud_at_equal_mesh(quick):
    rows, _, _ = quick
    for p, g in zip(_series(rows, "phong"), _series(rows, "gouraud"), strict=True):
        assert p["level"] == g["level"]
        assert p["rmse_f"] < g["rmse_f"] and p["max_f"] < g["max_f"], (p["level"],)


def test_convergence_slopes_follow_theory(quick):
    rows, _, _ = quick
    phong = [r for r in _series(rows, "phong") if r["level"] >= 2]
    slope = np.polyfit(np.log([r["edge_len"] for r in phong]),
                       np.log([r["rmse_f"] for r in phong]), 1)[0]
    assert 1.7 <= slope <= 2.3, slope
    gouraud = an.local_slopes([r for r in _series(rows, "gouraud") if r["level"] >= 4])
    assert 1.6 <= gouraud[0] <= 2.4, gouraud
    flat = an.local_slopes([r for r in _series(rows, "flat") if r["level"] >= 3])
    assert all(0.8 <= s <= 1.3 for s in flat), flat


def test_flip_metric(quick):
    """FLIP (flip-evaluator) on one point: 0 for identical images, larger for coarser."""
    from glshade.accuracy.metrics import compare, flip_available

    assert flip_available() is None
    scene = sweep_scene(gs.icosphere(2, material=material(32.0)), "phong")
    truth = render_exact(scene, SURFACES["sphere"], (128, 128))
    same, _ = compare(truth, truth, flip=True)
    assert same["flip_mean"] == 0.0 and same["max_f"] == 0.0
    with gs.Renderer(size=(128, 128)) as r:
        coarse = compare(r.render(scene, "gouraud"), truth, flip=True)[0]
        fine = compare(r.render(scene.replace(meshes=[gs.icosphere(4, material=material(
            32.0))]), "gouraud"), truth, flip=True)[0]
    assert coarse["flip_mean"] > fine["flip_mean"] > 0


def test_sphere_ground_truth_is_exact():
    """Ray-cast coverage is the analytic disc and the centre pixel has the analytic colour."""
    scene = sweep_scene(gs.icosphere(1, material=material(32.0)), "phong")
    scene = scene.replace(camera=gs.Camera(eye=(0, 0, 4), projection="orthographic",
                                           height=2.5, near=0.5, far=10))
    truth = render_exact(scene, SURFACES["sphere"], (201, 201))
    assert abs(truth.mask.sum() - math.pi * (201 / 2.5) ** 2) < 2 * math.pi * 201 / 2.5
    L = -np.array([-1.0, -1.0, -1.2]) / np.linalg.norm([-1.0, -1.0, -1.2])
    R = 2 * L[2] * np.array([0, 0, 1.0]) - L            # N = V = +z at the centre
    expected = 0.1 * 0.2 + 0.55 * L[2] + 0.4 * max(R[2], 0) ** 32
    assert abs(truth.color[100, 100, 0] - expected) < 1e-12


def test_torus_hits_lie_on_the_surface():
    torus = ExactSurface("torus", major=1.0, minor=0.35)
    cam = gs.Camera(eye=(0.3, 2.5, 2.0))
    hits = cast(torus, cam, (96, 96))
    p = hits.P[hits.mask] + np.asarray(cam.eye)
    f = np.hypot(np.hypot(p[:, 0], p[:, 1]) - 1.0, p[:, 2]) - 0.35
    assert hits.mask.sum() > 1000 and np.abs(f).max() < 1e-9


def test_rule_constants_match_accuracy_md():
    assert gouraud_rule.specular_edge_angle(1, 0.4, "phong") == pytest.approx(7.0, abs=0.06)
    assert gouraud_rule.specular_edge_angle(1, 0.4, "blinn") == pytest.approx(13.9, abs=0.1)
    assert gouraud_rule.specular_edge_angle(32, 0.4, "phong") == pytest.approx(1.23, abs=0.01)
    assert gouraud_rule.terminator_edge_angle(0.55) == pytest.approx(1.5, abs=0.02)
    assert gouraud_rule.specular_edge_angle(32, 0.0) == math.inf


def test_gouraud_enough_on_a_dull_sphere():
    dull = gs.Material(ambient=0.1, diffuse=0.55, specular=0.0)
    lit = gs.Scene(meshes=[gs.icosphere(2, material=dull)],
                   lights=[gs.DirectionalLight(direction=(0, 0, -1))], camera=gs.Camera())
    assert gouraud_rule.gouraud_enough(lit, lit.meshes[0])          # no highlight, no terminator
    shiny = sweep_scene(gs.icosphere(2, material=material(32.0)), "phong")
    assert not gouraud_rule.gouraud_enough(shiny, shiny.meshes[0])


def test_advisor_pick_meets_its_budget_when_rendered():
    scene = sweep_scene(gs.icosphere(2, material=material(32.0)), "phong")
    advice = gs.advise(scene, max_error=1.0, size=(256, 256), shadings=("phong", "gouraud"),
                       frames=2, max_triangles=100_000)
    assert advice.shading == "phong", str(advice)     # Gouraud needs 16x the triangles here
    assert "levels" in str(advice) and advice.best.error <= 1.0
    with gs.Renderer(size=(256, 256)) as r:
        frame = r.render(advice.scene, advice.shading)
    from glshade.accuracy.metrics import compare
    truth = render_exact(advice.scene, SURFACES["sphere"], (256, 256))
    assert compare(frame, truth)[0]["max_f"] <= 1.0
    assert callable(gs.advise.main)


def test_ladder_recognises_exact_surfaces():
    from glshade.accuracy.ladder import identify, ladder

    spin = np.diag([1.1, 0.8, 0.6, 1.0])
    assert identify(gs.icosphere(2, radius=2.0)).radius == pytest.approx(2.0)
    assert identify(gs.icosphere(2, model_matrix=spin)).kind == "sphere"   # an ellipsoid
    t = identify(gs.torus(0.9, 0.3, 24, 12))
    assert t.kind == "torus" and (t.major, t.minor) == pytest.approx((0.9, 0.3))
    assert identify(gs.cube()) is None
    surface, rungs = ladder(gs.cube(), max_triangles=1000)
    assert surface is None and [r.triangles for r in rungs] == [12, 48, 192, 768]


def test_advisor_on_a_mesh_without_exact_surface():
    """A faceted cube: flat shading is exact there (face normals, directional light) and the
    error is measured against Phong on the same geometry."""
    scene = gs.Scene(meshes=[gs.cube(1.2, material=material(32.0),
                                     model_matrix=np.array([[0.8, 0, 0.6, 0], [0, 1, 0, 0],
                                                            [-0.6, 0, 0.8, 0], [0, 0, 0, 1]]))],
                     lights=[gs.DirectionalLight(direction=(-1, -1, -1.2))],
                     camera=gs.Camera(eye=(0.5, 1.0, 3.5)))
    advice = gs.advise(scene, max_error=1.0, size=(128, 128), frames=2, max_triangles=3000)
    assert advice.shading is not None and advice.best.error <= 1.0, str(advice)
    assert advice.best.basis == "Phong on the same meshes"


def test_advise_command_reads_a_scene_file(tmp_path, capsys):
    path = tmp_path / "ball.toml"
    path.write_text('ambient = 0.2\n[camera]\neye = [0, 0, 3.5]\nfov_y = 40\n\n'
                    '[[meshes]]\nname = "ball"\nprimitive = "icosphere"\nsubdivisions = 2\n'
                    'material = { ambient = 0.1, diffuse = 0.55, specular = 0.4, '
                    'shininess = 32 }\n\n[[lights]]\nkind = "directional"\n'
                    'direction = [-1, -1, -1.2]\n')
    status = gs.advise.main([str(path), "--max-error", "2", "--size", "128x128",
                             "--frames", "2", "--max-triangles", "30000"])
    out = capsys.readouterr().out
    assert status == 0 and "-> phong with ball: icosphere level" in out, out

"""``glshade study`` and glshade.study.study: a smoke sweep on a small mesh (2 levels x 2
shininess values at 64x64); the long sweep is the user's, not the suite's."""
import csv
import json

import numpy as np
import pytest
import trimesh
from PIL import Image

import glshade as gs
from glshade.cli.main import main
from glshade.study import study
from glshade.study.output import pareto_front
from glshade.study.refine import scene_levels, subdivide

SMOKE = ["--levels", "0,1", "--shininess", "20,120", "--size", "64x64", "--repeats", "1",
         "--quiet"]


@pytest.fixture(scope="module")
def ball(tmp_path_factory):
    path = tmp_path_factory.mktemp("mesh") / "ball.stl"
    trimesh.creation.icosphere(subdivisions=1).export(path)       # 80 triangles
    return path


def test_study_command_writes_tables_plots_and_cells(tmp_path, capsys, ball):
    out = tmp_path / "study"
    assert main(["study", str(ball), "-o", str(out)] + SMOKE) == 0
    text = capsys.readouterr().out
    assert "study of ball.stl: midpoint subdivision, 64x64" in text
    rows = list(csv.DictReader((out / "study.csv").open()))
    assert [(r["level"], r["shininess"]) for r in rows] == [("0", "20.0"), ("0", "120.0"),
                                                             ("1", "20.0"), ("1", "120.0")]
    assert [int(r["triangles"]) for r in rows] == [80, 80, 320, 320]
    assert all(r["within_targets"] == "True" for r in rows)
    data = json.loads((out / "study.json").read_text())
    assert data["encoding"] == "8-bit sRGB levels" and len(data["rows"]) == 4
    # the cell's numbers are compare --split's: the same levels, the same figure
    first = json.loads((out / "cells" / rows[0]["images"] / "numbers.json").read_text())
    assert first["gouraud_vs_phong"]["levels"] == "sRGB"
    assert int(rows[0]["max"]) == first["gouraud_vs_phong"]["max"]
    for name in ("error_vs_refinement.png", "error_vs_time.png"):
        assert Image.open(out / name).size[0] >= 600
    for r in rows:
        cell = out / "cells" / r["images"]
        assert sorted(p.name for p in cell.iterdir()) == [
            "diff.png", "gl_vs_reference.png", "gouraud.png", "numbers.json", "phong.png",
            "reference_gouraud.png", "reference_phong.png"]
        assert json.loads((cell / "numbers.json").read_text())["gouraud_vs_phong"]["max"] == \
            int(r["max"])


def test_refinement_shrinks_the_error_and_keeps_phong(ball):
    result = study(ball, levels=(0, 1, 2), shininess=(120.0,), size=(96, 96), repeats=1,
                   reference=False)
    maxima = [r.max for r in result.rows]
    assert maxima[0] > maxima[1] > maxima[2] and result.rows[0].reference_max is None
    assert [r.triangles for r in result.rows] == [80, 320, 1280]


def test_midpoint_subdivision_keeps_the_surface_and_interpolates_normals():
    mesh = gs.icosphere(1)
    fine = subdivide(mesh)
    assert fine.triangle_count == 4 * mesh.triangle_count
    # new vertices are edge midpoints (inside the sphere), with unit normals along the radius
    r = np.linalg.norm(fine.positions, axis=1)
    assert r.max() == pytest.approx(1.0) and r.min() < 0.96
    radial = fine.positions / r[:, None]
    assert np.abs(np.sum(radial * fine.normals, axis=1) - 1).max() < 1e-12
    loop = subdivide(mesh, "loop")
    assert loop.triangle_count == 4 * mesh.triangle_count and loop.normals_source.startswith(
        "area-weighted")


def test_a_primitives_own_levels(tmp_path, capsys):
    result = study(gs.icosphere, tmp_path / "s", levels=(1, 2), shininess=(50.0,),
                   size=(48, 48), repeats=1, reference=False, progress=True)
    assert [r.triangles for r in result.rows] == [80, 320]
    assert "study" in capsys.readouterr().err        # the progress bar
    assert result.source == "icosphere" and (tmp_path / "s" / "study.csv").is_file()


def test_scene_levels_refuses_bad_levels():
    with pytest.raises(ValueError, match="levels >= 0"):
        list(scene_levels(gs.Scene(meshes=[gs.icosphere(0)]), [-1]))
    with pytest.raises(ValueError, match="subdivision: expected one of midpoint, loop"):
        list(scene_levels(gs.Scene(meshes=[gs.icosphere(0)]), [0], "butterfly"))


def test_pareto_front():
    points = [(5.0, 20.0), (3.0, 30.0), (4.0, 30.0), (9.0, 0.0), (7.0, 25.0)]
    assert pareto_front(points) == [(3.0, 30.0), (5.0, 20.0), (9.0, 0.0)]


@pytest.mark.parametrize("text", ["0,x", "0,1.5", ""])
def test_levels_must_be_integers(tmp_path, capsys, ball, text):
    with pytest.raises(SystemExit) as exc:
        main(["study", str(ball), "-o", str(tmp_path / "s"), "--levels", text])
    assert exc.value.code == 2
    assert "argument --levels: expected comma-separated integers" in capsys.readouterr().err


@pytest.mark.parametrize("args, words", [
    (["--levels", "0,9"], "--levels: expected levels 0..6"),
    (["--shininess", "-1"], "--shininess: Phong exponents must be >= 0"),
])
def test_bad_options_are_one_line(tmp_path, capsys, ball, args, words):
    assert main(["study", str(ball), "-o", str(tmp_path / "s")] + args) == 2
    assert words in capsys.readouterr().err


def test_a_missing_mesh_creates_no_folder(tmp_path, capsys):
    assert main(["study", str(tmp_path / "nope.stl"), "-o", str(tmp_path / "s")]) == 2
    assert "nope.stl" in capsys.readouterr().err and not (tmp_path / "s").exists()

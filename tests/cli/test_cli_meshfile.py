"""``glshade render MESHFILE`` and ``glshade compare MESHFILE``: the default studio."""
from pathlib import Path

import numpy as np
import pytest
import trimesh
from PIL import Image

from glshade.cli.main import main
from glshade.io.studio import load_input
from glshade.model import presets

SMALL = ["--size", "96x72"]
ASSETS = Path(__file__).resolve().parents[2] / "assets"


@pytest.fixture(scope="module")
def student_files(tmp_path_factory):
    """A capsule .obj, an annulus .ply, and a far-away small part as .stl and .glb."""
    d = tmp_path_factory.mktemp("student")
    trimesh.creation.capsule(height=2, radius=0.5).export(d / "capsule.obj")
    trimesh.creation.annulus(r_min=0.5, r_max=1.0, height=0.3, sections=48).export(d / "ring.ply")
    part = trimesh.creation.icosphere(subdivisions=3)
    part.apply_transform(np.diag([0.02, 0.03, 0.02, 1.0]))
    part.apply_translation((100, 0, 0))
    part.export(d / "part.stl")
    part.export(d / "part.glb")
    return d


@pytest.mark.parametrize("name", ["capsule.obj", "ring.ply", "part.stl", "part.glb"])
def test_render_a_mesh_file_framed_and_lit(student_files, tmp_path, name, capsys):
    out = tmp_path / "x.png"
    assert main(["render", str(student_files / name), "-o", str(out), *SMALL]) == 0
    assert f"{name}: phong, 96x72" in capsys.readouterr().out
    img = np.asarray(Image.open(out).convert("RGB")).astype(int)
    lit = img.max(axis=2) > 0
    assert 0.1 < lit.mean() < 0.8
    assert not (lit[0].any() or lit[-1].any() or lit[:, 0].any() or lit[:, -1].any())
    assert img.max() > 100         # the key light reaches it (ambient alone: 72 sRGB levels)


def test_studio_scene_preset_shininess_and_lights(student_files):
    sf = load_input(student_files / "part.stl", (96, 72), "gold", 80.0)
    (mesh,) = sf.scene.meshes
    assert mesh.material.shininess == 80.0
    assert np.allclose(mesh.material.specular, presets.COLOURS["gold"])   # decoded table
    assert len(sf.scene.lights) == 3 and sf.inputs == ((student_files / "part.stl").resolve(),)
    assert len(mesh.positions) == 642              # the STL's corners merged
    creased = load_input(student_files / "ring.ply", crease_angle=30).scene.meshes[0]
    smooth = load_input(student_files / "ring.ply", crease_angle=180).scene.meshes[0]
    assert len(creased.positions) > len(smooth.positions)
    default = load_input(student_files / "ring.ply").scene.meshes[0]  # the studio's 60 deg
    assert len(default.positions) == len(creased.positions)  # the ring's 90 deg edges split


def test_compare_a_mesh_file(student_files, tmp_path, capsys):
    out = tmp_path / "c.png"
    assert main(["compare", str(student_files / "part.stl"), "-o", str(out), *SMALL,
                 "--repeats", "1"]) == 0
    text = capsys.readouterr().out
    assert "|Gouraud - Phong|: max" in text and out.is_file()


def test_mesh_file_errors(student_files, tmp_path, capsys):
    (tmp_path / "notes.txt").write_text("hello")
    for argv, message in (
            (["render", str(tmp_path / "notes.txt")], "unsupported file extension '.txt'"),
            (["render", str(student_files / "part.stl"), "--preset", "golld"],
             "--preset: 'golld' is not one of"),
            (["render", str(student_files / "part.stl"), "--shininess", "-1"], "--shininess"),
            (["render", str(tmp_path / "missing.stl")], "no such mesh file"),
            (["compare", str(ASSETS / "torus.toml"), "--preset", "gold"],
             "--preset, --shininess, --crease-angle and --no-file-materials apply to a mesh file")):
        assert main(argv + SMALL + ["-o", str(tmp_path / "e.png")]) == 2, argv
        err = capsys.readouterr().err.strip()
        assert err.startswith("glshade: error:") and message in err and "\n" not in err, err
    assert not (tmp_path / "e.png").exists()


def test_a_missing_mesh_file_suggests_the_closest_names(tmp_path, capsys):
    """``glshade render bal.stl`` next to ball.stl and balls.stl names both (difflib);
    a name like nothing there gets no suggestion."""
    for name in ("ball.stl", "balls.stl", "teapot.obj"):
        (tmp_path / name).write_text("solid x\nendsolid x\n")
    assert main(["render", str(tmp_path / "bal.stl"), "-o", str(tmp_path / "e.png")]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (f"glshade: error: {tmp_path / 'bal.stl'}: no such mesh file; did you mean "
                   "'ball.stl' or 'balls.stl'?"), err
    assert main(["render", str(tmp_path / "ball.obj"), "-o", str(tmp_path / "e.png")]) == 2
    assert capsys.readouterr().err.strip().endswith("did you mean 'ball.stl' or 'balls.stl'?")
    assert main(["render", str(tmp_path / "zzzzzz.stl"), "-o", str(tmp_path / "e.png")]) == 2
    assert capsys.readouterr().err.strip().endswith("zzzzzz.stl: no such mesh file")

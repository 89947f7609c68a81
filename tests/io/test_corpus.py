"""Real mesh files no one here wrote (tests/data/tinyobjloader, MIT): each renders in the
default studio with GL matching the reference, or is refused in one line (docs/assets.md)."""
from pathlib import Path

import glshade as gs
from glshade.cli.main import main
from glshade.io.studio import load_input

DATA = Path(__file__).resolve().parents[1] / "data" / "tinyobjloader"


def test_an_obj_with_an_mtl_renders_its_material_groups(renderer):
    scene = load_input(DATA / "cube.obj").scene
    assert sorted(m.name for m in scene.meshes) == ["cube:green", "cube:red", "cube:white"]
    gl = renderer.render(scene, "phong")
    gs.assert_close(gl, gs.render_reference(scene, "phong", renderer.size))
    colours = {m.name: m.material.diffuse for m in scene.meshes}
    assert colours["cube:red"] == (1.0, 0.0, 0.0) and colours["cube:green"] == (0.0, 1.0, 0.0)
    c = gl.color[gl.mask]
    assert ((c[:, 0] > 2 * c[:, 1] + 0.05) & (c[:, 0] > 2 * c[:, 2] + 0.05)).sum() > 200


def test_a_file_without_triangles_is_refused_in_one_line(capsys, tmp_path):
    rc = main(["render", str(DATA / "points-prim.obj"), "-o", str(tmp_path / "x.png")])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and err.count("\n") == 0, err
    assert err.endswith("points-prim.obj: contains no triangles"), err
    assert not list(tmp_path.iterdir())

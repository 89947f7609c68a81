"""Scene files (no GL): TOML and JSON give the same scene, the examples in assets/ load,
transforms / normals / presets mean what docs/scene-files.md says, and a scene file reads nothing
but the files it names."""
import json
import math
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import glshade as gs
from glshade.compare.shading import DEFAULT_SCENE
from glshade.io.scenefile import load_scene
from glshade.model import presets

ASSETS = Path(__file__).resolve().parents[2] / "assets"
EXAMPLES = ["highlight_miss.toml", "materials.toml", "spotlight.json", "torus.toml",
            "knot.toml"]

TOML = """
ambient = [0.1, 0.2, 0.3]
background = 0.05
specular_model = "blinn"
two_sided = true
size = [64, 48]

[camera]
eye = [1, 2, 5]
fov_y = 30
near = 0.5
far = 50

[[meshes]]
name = "ball"
primitive = "uv_sphere"
segments = 12
rings = 6
translate = [1, 0, 0]
rotate = [0, 90, 0]
scale = 2
material = { preset = "gold", shininess = 10 }

[[lights]]
kind = "spot"
position = [0, 3, 3]
direction = [0, -1, -1]
intensity = [1, 0.5, 0.25]
cutoff = 30
exponent = 2

[[lights]]
kind = "directional"
direction = [0, 0, -1]
intensity = 0.5
"""
JSON = {"ambient": [0.1, 0.2, 0.3], "background": 0.05, "specular_model": "blinn",
        "two_sided": True, "size": [64, 48],
        "camera": {"eye": [1, 2, 5], "fov_y": 30, "near": 0.5, "far": 50},
        "meshes": [{"name": "ball", "primitive": "uv_sphere", "segments": 12, "rings": 6,
                    "translate": [1, 0, 0], "rotate": [0, 90, 0], "scale": 2,
                    "material": {"preset": "gold", "shininess": 10}}],
        "lights": [{"kind": "spot", "position": [0, 3, 3], "direction": [0, -1, -1],
                    "intensity": [1, 0.5, 0.25], "cutoff": 30, "exponent": 2},
                   {"kind": "directional", "direction": [0, 0, -1], "intensity": 0.5}]}


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_toml_and_json_give_the_same_scene(tmp_path):
    a = load_scene(write(tmp_path, "s.toml", TOML))
    b = load_scene(write(tmp_path, "s.json", json.dumps(JSON)))
    for sf in (a, b):
        s = sf.scene
        assert sf.size == (64, 48)
        assert s.ambient == (0.1, 0.2, 0.3) and s.background == (0.05,) * 3
        assert s.specular_model == "blinn" and s.two_sided is True
        assert s.camera == gs.Camera(eye=(1, 2, 5), fov_y=30, near=0.5, far=50)
        assert s.lights == (gs.SpotLight(position=(0, 3, 3), direction=(0, -1, -1),
                                         intensity=(1, 0.5, 0.25), cutoff=30, exponent=2),
                            gs.DirectionalLight(direction=(0, 0, -1), intensity=0.5))
        m = s.meshes[0]
        assert m.name == "ball" and m.material == presets.preset("gold", shininess=10)
    np.testing.assert_array_equal(a.scene.meshes[0].positions, b.scene.meshes[0].positions)
    np.testing.assert_array_equal(a.scene.meshes[0].model_matrix, b.scene.meshes[0].model_matrix)


def test_transform_is_translate_rotate_scale(tmp_path):
    m = load_scene(write(tmp_path, "s.toml", TOML)).scene.meshes[0].model_matrix
    # scale 2, then 90 degrees about y (x -> -z), then translate (1, 0, 0)
    np.testing.assert_allclose(m @ [1, 0, 0, 1], [1, 0, -2, 1], atol=1e-12)
    np.testing.assert_allclose(m @ [0, 1, 0, 1], [1, 2, 0, 1], atol=1e-12)
    # rotate = [x, y, z] applies x first: Rz @ Ry @ Rx
    text = TOML.replace("rotate = [0, 90, 0]", "rotate = [90, 90, 0]").replace("scale = 2", "")
    m = load_scene(write(tmp_path, "r.toml", text)).scene.meshes[0].model_matrix
    np.testing.assert_allclose(m @ [0, 1, 0, 0], [1, 0, 0, 0], atol=1e-12)  # y -> z -> x


def test_matrix_rows_are_rows(tmp_path):
    rows = [[0, -1, 0, 3], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    text = f'[[meshes]]\nprimitive = "cube"\nmatrix = {json.dumps(rows)}\n'
    m = load_scene(write(tmp_path, "s.toml", text)).scene.meshes[0].model_matrix
    np.testing.assert_array_equal(m, rows)


def test_primitive_parameters(tmp_path):
    text = ('[[meshes]]\nprimitive = "torus"\nmajor_sections = 10\nminor_sections = 6\n'
            '[[meshes]]\nprimitive = "plane"\ndivisions = 3\n'
            '[[meshes]]\nprimitive = "icosphere"\nsubdivisions = 0\nradius = 2\n')
    torus, plane, ico = load_scene(write(tmp_path, "s.toml", text)).scene.meshes
    assert torus.triangle_count == 2 * 10 * 6 and plane.triangle_count == 2 * 9
    assert ico.triangle_count == 20
    np.testing.assert_allclose(np.linalg.norm(ico.positions, axis=1), 2.0)


def test_normals_choice(tmp_path):
    base = '[[meshes]]\nfile = "{f}"\nnormals = "{n}"\n'
    knot = ASSETS / "knot.obj"
    for choice in ("file", "smooth", "faceted"):
        mesh = load_scene(write(tmp_path, "s.toml", base.format(f=knot, n=choice))).scene.meshes[0]
        if choice == "file":
            assert mesh.normals_source == "given"
            np.testing.assert_array_equal(mesh.normals, gs.load_mesh(knot).normals)
        elif choice == "smooth":
            assert mesh.normals_source == "area-weighted"
            ref = gs.Mesh(gs.load_mesh(knot).positions, gs.load_mesh(knot).faces)
            np.testing.assert_allclose(mesh.normals, ref.normals)
        else:
            assert len(mesh.positions) == 3 * mesh.triangle_count == 3 * 3200
            np.testing.assert_allclose(mesh.normals[0::3], mesh.face_normals)
            np.testing.assert_array_equal(mesh.normals[0::3], mesh.normals[1::3])


def test_material_forms(tmp_path):
    def material(value):
        text = f'[[meshes]]\nprimitive = "cube"\nmaterial = {value}\n'
        return load_scene(write(tmp_path, "s.toml", text)).scene.meshes[0].material

    gold = presets.COLOURS["gold"]
    assert material('"gold"').specular == pytest.approx(gold)       # metal: ks = the colour
    assert material('"gold"').diffuse == pytest.approx([0.4 * c for c in gold])
    red = material('{ preset = "plastic", color = "red", shininess = 80 }')
    assert red.diffuse == presets.COLOURS["red"] and red.specular == (0.5,) * 3
    assert red.shininess == 80
    planet = material('{ preset = "planet", color = [0.1, 0.2, 0.3] }')
    assert planet.specular == (0, 0, 0) and planet.shininess == 0
    assert planet.diffuse == (0.1, 0.2, 0.3)
    assert material('{ diffuse = 0.25 }') == gs.Material(diffuse=0.25)
    assert material('"red plastic"') == presets.preset("plastic", "red")


def test_examples_load_and_builtin_scene_is_the_asset():
    for name in EXAMPLES:
        sf = load_scene(ASSETS / name)
        assert sf.scene.meshes and sf.size is not None
    assert (ASSETS / "highlight_miss.toml").read_bytes() == DEFAULT_SCENE.read_bytes()
    knot = load_scene(ASSETS / "knot.toml")
    assert knot.inputs == ((ASSETS / "knot.toml").resolve(), (ASSETS / "knot.obj").resolve())


def test_presets_listing_names_everything():
    text = presets.listing()
    for name in list(presets.PRESETS) + list(presets.COLOURS):
        assert f"  {name} " in text


def test_a_mesh_cannot_make_glshade_read_other_files(tmp_path):
    """An OBJ naming a material library (and a texture in it): never opened, warned about."""
    secret = tmp_path / "secret.mtl"
    secret.write_text("newmtl m\nmap_Kd secret.png\n")
    (tmp_path / "m.obj").write_text(f"mtllib {secret}\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                    "usemtl m\nf 1 2 3\n")
    scene = write(tmp_path, "s.toml", '[[meshes]]\nfile = "m.obj"\n')
    opened = []
    active = [True]

    def hook(event, args):
        if active[0] and event == "open" and isinstance(args[0], (str, bytes, Path)):
            opened.append(str(args[0]))

    sys.addaudithook(hook)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            sf = load_scene(scene)
    finally:
        active[0] = False
    assert sf.scene.meshes[0].triangle_count == 1
    read = {Path(p).resolve() for p in opened if str(tmp_path) in p}
    assert read == {scene.resolve(), (tmp_path / "m.obj").resolve()}, opened
    assert any(f"refers to {secret}; not read" in str(w.message) for w in caught)


def test_mesh_path_must_be_a_regular_file(tmp_path):
    (tmp_path / "dir.obj").mkdir()
    scene = write(tmp_path, "s.toml", '[[meshes]]\nfile = "dir.obj"\n')
    with pytest.raises(gs.SceneError, match=r"meshes\[0\]\.file: no such file: "):
        load_scene(scene)


def test_rotation_degrees_match_math():
    from glshade.io.scenemesh import _axis_rotation

    r = _axis_rotation(2, math.pi / 2)
    np.testing.assert_allclose(r @ [1, 0, 0, 0], [0, 1, 0, 0], atol=1e-15)


def test_documented_scene_file_examples_load(tmp_path):
    """The complete TOML example and the inline JSON of docs/scene-files.md."""
    section = (ASSETS.parent / "docs" / "scene-files.md").read_text()
    toml_text = section.split("```toml\n", 1)[1].split("```", 1)[0]
    (tmp_path / "knot.obj").write_bytes((ASSETS / "knot.obj").read_bytes())
    sf = load_scene(write(tmp_path, "example.toml", toml_text))
    assert [m.name for m in sf.scene.meshes] == ["ball", "knot"] and len(sf.scene.lights) == 2
    assert sf.scene.meshes[0].material == presets.preset("plastic", "red", shininess=64)
    assert sf.shading == "phong" and sf.scene.lights[0].range == 12.0
    inline = section.split("The same in JSON: `", 1)[1].split("`", 1)[0]
    sf = load_scene(write(tmp_path, "example.json", inline.replace("\n", " ")))
    assert sf.scene.meshes[0].material == presets.preset("gold")


@pytest.mark.parametrize("ext", ["obj", "ply", "stl", "off", "glb"])
def test_every_mesh_format_loads_from_bytes(ext, tmp_path):
    import trimesh

    trimesh.load(ASSETS / "knot.obj", process=False).export(tmp_path / f"k.{ext}")
    sf = load_scene(write(tmp_path, "s.toml", f'[[meshes]]\nfile = "k.{ext}"\n'))
    assert sf.scene.meshes[0].triangle_count == 3200
    assert sf.inputs[1] == (tmp_path / f"k.{ext}").resolve()


def test_camera_depth_mode(tmp_path):
    """``depth = "reversed"`` in an explicit or a fitted [camera]; a typo names the field."""
    base = '[[meshes]]\nprimitive = "icosphere"\n'
    sf = load_scene(write(tmp_path, "a.toml", base + '[camera]\neye = [0, 0, 5]\n'
                                                     'depth = "reversed"\n'))
    assert sf.scene.camera == gs.Camera(eye=(0, 0, 5), depth="reversed")
    sf = load_scene(write(tmp_path, "b.toml", base + '[camera]\nfit = true\ndepth = "reversed"\n'))
    assert sf.scene.camera.depth == "reversed"
    assert load_scene(write(tmp_path, "c.toml", base)).scene.camera.depth == "standard"
    with pytest.raises(gs.SceneError, match=r"camera\.depth: 'reverse' is not one of standard, "
                                            r"reversed; did you mean 'reversed'\?"):
        load_scene(write(tmp_path, "d.toml", base + '[camera]\nfit = true\ndepth = "reverse"\n'))


def test_every_unknown_key_is_reported_at_once(tmp_path):
    """Three typos in three tables: one header line, then one line per key, in file order;
    a value error elsewhere (subdivisions = 99) waits until the keys are right."""
    path = tmp_path / "s.toml"
    path.write_text('ambiant = 0.2\n[camera]\nfov = 30\n[[meshes]]\nprimitive = "icosphere"\n'
                    'subdivison = 2\nsubdivisions = 99\nmaterial = { shinyness = 4 }\n')
    with pytest.raises(gs.SceneError) as info:
        load_scene(path)
    lines = str(info.value).splitlines()
    assert lines[0] == f"{path}: 4 unknown keys (fix them all):"
    assert [ln.split(":")[0].strip() for ln in lines[1:]] == [
        "ambiant", "camera.fov", "meshes[0].subdivison", "meshes[0].material.shinyness"]
    assert "did you mean 'fov_y'?" in lines[2] and "did you mean 'subdivisions'?" in lines[3]
    path.write_text('[[meshes]]\nprimitive = "icosphere"\nsubdivisions = 99\n')
    with pytest.raises(gs.SceneError, match=r"subdivisions: must be in 0\.\.7"):
        load_scene(path)


def test_printable_escapes_every_character_that_would_break_a_line():
    from glshade.io.schema import printable

    assert printable("ambient") == "ambient"
    assert printable("a\x1eb\u2028c\x85d\te") == "a\\x1eb\\u2028c\\x85d\\te"
    assert printable("gr\u00fcn") == "gr\u00fcn"          # printable non-ASCII stays as it is

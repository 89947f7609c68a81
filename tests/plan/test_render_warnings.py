"""Warnings, never silence: empty frames say why, unlit scenes say so."""
import warnings

import pytest
import trimesh

import glshade as gs
from glshade.cli.main import main

SIZE = (48, 40)
LIGHT = [gs.PointLight(position=(2.0, 2.0, 3.0))]
SPHERE = gs.icosphere(2)


def render_warnings(scene, backend="gl", renderer=None, **kwargs) -> list[str]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        if backend == "gl":
            frame = renderer.render(scene, **kwargs)
        else:
            frame = gs.render_reference(scene, size=SIZE, **kwargs)
    assert frame.mask.shape == (SIZE[1], SIZE[0])
    return [str(w.message) for w in caught if issubclass(w.category, gs.RenderWarning)]


@pytest.fixture(scope="module")
def small(make_renderer):
    return make_renderer(SIZE)


def test_a_framed_lit_scene_warns_nothing(small):
    assert render_warnings(gs.Scene(meshes=[SPHERE], lights=LIGHT), renderer=small) == []


@pytest.mark.parametrize("backend", ["gl", "reference"])
@pytest.mark.parametrize("camera,kwargs,reason", [
    (gs.Camera(eye=(0, 0, -3), target=(0, 0, -6)), {}, "behind the camera"),
    (gs.Camera(eye=(0, 0, 3), target=(0, 30, 3.5)), {}, "outside the view frustum"),
    (gs.Camera(eye=(0, 0, 0.1), target=(0, 0, -1), near=0.01), {"cull": "back"}, "culled"),
    (gs.Camera(eye=(0, 0, 3e6), far=4e6, near=1e6), {}, "zero size"),
    # inside the mesh: everything in view beyond far (or nearer than near) is clipped away;
    # this used to be reported as "triangles fall between pixel centres"
    (gs.Camera(eye=(0, 0, 0), target=(0, 0, -1), near=0.1, far=0.5), {},
     "every part of it in view lies beyond the far plane (far=0.5; the nearest is at 0.9"),
    (gs.Camera(eye=(0, 0, 0), target=(0, 0, -1), near=2, far=10), {},
     "every part of it in view lies nearer than the near plane (near=2"),
])
def test_an_empty_frame_says_why(small, backend, camera, kwargs, reason):
    scene = gs.Scene(meshes=[SPHERE], lights=LIGHT, camera=camera)
    messages = render_warnings(scene, backend, small, **kwargs)
    empty = [m for m in messages if m.startswith("the frame covers no pixels")]
    assert len(empty) == 1 and f"icosphere2: {reason}" in empty[0], messages


def test_zero_area_mesh_is_zero_size(small):
    with pytest.warns(gs.MeshWarning, match="have zero (length|area)"):
        flat = gs.Mesh([[0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 1, 2]])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gs.MeshWarning)
        messages = render_warnings(gs.Scene(meshes=[flat], lights=LIGHT), renderer=small)
    assert any("zero size (every face has zero area)" in m for m in messages), messages


@pytest.mark.parametrize("backend", ["gl", "reference"])
def test_no_lights_and_lights_reaching_nothing(small, backend):
    messages = render_warnings(gs.Scene(meshes=[SPHERE]), backend, small)
    assert messages == ["the scene has no lights: meshes show only ambient and emissive terms "
                        "(flat silhouettes); add a [[lights]] table or pass lights="]
    far = gs.Scene(meshes=[SPHERE], lights=[gs.PointLight(position=(0, 0, 3e5),
                                                          attenuation=(0, 0, 1))])
    messages = render_warnings(far, backend, small)
    assert len(messages) == 1 and "none of the scene's 1 lights reaches a drawn mesh" in \
        messages[0]


def test_a_spot_cone_that_misses_every_mesh(small):
    away = gs.SpotLight(position=(0, 0, 3), direction=(0, 1, 0), cutoff=20)
    messages = render_warnings(gs.Scene(meshes=[SPHERE], lights=LIGHT + [away]), renderer=small)
    assert messages == ["lights[1]: the spot light's cone (cutoff 20°, direction (0, 1, 0)) "
                        "misses every mesh; aim it at the mesh: direction = target - position, "
                        "e.g. (0, 0, -1)"]
    aimed = gs.SpotLight(position=(0, 0, 3), direction=(0, 0, -1), cutoff=20)
    assert render_warnings(gs.Scene(meshes=[SPHERE], lights=[aimed]), renderer=small) == []


def write_scene(folder, body):
    trimesh.creation.icosphere(subdivisions=2).export(folder / "ball.stl")
    (folder / "s.toml").write_text('[[meshes]]\nfile = "ball.stl"\n' + body)
    return str(folder / "s.toml")


def test_cli_warns_one_line_each_and_strict_exits_1(tmp_path, capsys):
    out = tmp_path / "o.png"
    unlit = write_scene(tmp_path, "")
    assert main(["render", unlit, "-o", str(out), "--size", "32x32"]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["glshade: warning: the scene has no lights: meshes show only ambient and "
                   "emissive terms (flat silhouettes); add a [[lights]] table or pass lights="]
    assert out.is_file()
    out.unlink()
    assert main(["render", unlit, "-o", str(out), "--size", "32x32", "--strict"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("glshade: error: the scene has no")
    assert err[0].endswith("(a warning; an error under --strict)")
    assert not out.exists()
    behind = write_scene(tmp_path, '[[lights]]\nkind = "point"\nposition = [0, 0, 3]\n'
                                   '[camera]\neye = [0, 0, -3]\ntarget = [0, 0, -6]\n')
    assert main(["compare", behind, "-o", str(tmp_path / "c.png"), "--size", "32x32",
                 "--repeats", "1", "--strict"]) == 1
    assert "behind the camera" in capsys.readouterr().err

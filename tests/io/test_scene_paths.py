"""Scene files from Python: gs.load_scene, and gs.render / Renderer.render given a path."""
from pathlib import Path

import numpy as np
import pytest

import glshade as gs

ASSETS = Path(__file__).resolve().parents[2] / "assets"
SCENE = """size = [40, 30]
[camera]
eye = [0, 0, 4]
[[meshes]]
primitive = "icosphere"
subdivisions = 2
[[lights]]
kind = "point"
position = [2, 2.5, 4]
"""


@pytest.fixture
def scene_file(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(SCENE)
    return path


def test_load_scene_is_public(scene_file):
    assert "load_scene" in gs.__all__
    loaded = gs.load_scene(scene_file)
    assert isinstance(loaded.scene, gs.Scene) and loaded.size == (40, 30)
    assert loaded.path == scene_file and loaded.inputs == (scene_file.resolve(),)


@pytest.mark.parametrize("as_text", [False, True])
def test_render_a_path_uses_the_files_size(scene_file, as_text):
    path = str(scene_file) if as_text else scene_file
    frame = gs.render(path, "gouraud", backend="reference")
    assert frame.size == (40, 30)
    same = gs.render(gs.load_scene(scene_file).scene, "gouraud", size=(40, 30),
                     backend="reference")
    np.testing.assert_array_equal(frame.color, same.color)
    assert gs.render(path, "gouraud", size=(20, 10), backend="reference").size == (20, 10)


def test_render_a_path_without_size_is_512(tmp_path):
    path = tmp_path / "nosize.toml"
    path.write_text(SCENE.replace("size = [40, 30]\n", ""))
    assert gs.load_scene(path).size is None
    assert gs.render(path, backend="reference", shading="flat").size == (512, 512)


def test_renderer_renders_a_path_at_its_own_size(scene_file, make_renderer):
    r = make_renderer((24, 16))
    frame = r.render(scene_file, "phong")
    assert frame.size == (24, 16)
    gs.assert_close(frame, gs.render(scene_file, "phong", size=(24, 16), backend="reference"))


def test_bad_paths_name_the_file(tmp_path, renderer):
    with pytest.raises(gs.SceneError, match="none.toml: no such scene file"):
        gs.render(tmp_path / "none.toml", backend="reference")
    with pytest.raises(gs.SceneError, match="none.toml: no such scene file"):
        renderer.render(str(tmp_path / "none.toml"))
    with pytest.raises(gs.SceneError, match="scene: expected a glshade.Scene, got int"):
        renderer.render(3)

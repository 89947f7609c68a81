"""The API is the CLI: ``gs.render(path)`` takes mesh files in the CLI's studio, ``size=N``
means N x N everywhere, presets are public (``gs.preset``), and a Scene without a camera is
framed as a scene file without one."""
import json

import numpy as np
import pytest
import trimesh

import glshade as gs
from glshade.batch.manifest import load_manifest
from glshade.cli.main import main


@pytest.fixture(scope="module")
def part(tmp_path_factory):
    path = tmp_path_factory.mktemp("api") / "part.stl"
    trimesh.creation.capsule(height=1.5, radius=0.4).export(path)
    return path


@pytest.mark.parametrize("size,cli_size", [(40, "40"), ((48, 32), "48x32")])
def test_render_a_mesh_file_from_python_as_the_cli_does(part, tmp_path, size, cli_size):
    out = tmp_path / "cli.npy"
    assert main(["render", str(part), "-o", str(out), "--size", cli_size]) == 0
    cli = np.load(out)
    for backend in ("gl", "reference"):
        frame = gs.render(part, size=size, backend=backend)
        assert frame.color.shape == cli.shape[:2] + (3,)
        assert 0.1 < frame.mask.mean() < 0.9              # framed by the studio camera
        if backend == "gl":
            assert np.array_equal(frame.color, cli[..., :3])   # the same studio scene
    with gs.Renderer(size=size) as r:                      # and a Renderer takes it too
        assert np.array_equal(r.render(str(part)).color, cli[..., :3])


def test_size_n_means_n_by_n_everywhere(tmp_path):
    scene = gs.Scene(meshes=[gs.icosphere(1)], lights=[gs.DirectionalLight()])
    assert gs.render(scene, size=24, backend="reference").size == (24, 24)
    assert gs.render_reference(scene, size=20).size == (20, 20)
    with gs.Renderer(size=16) as r:
        assert r.size == (16, 16) and r.render(scene).size == (16, 16)
    path = tmp_path / "s.toml"
    path.write_text('size = 28\n[[meshes]]\nprimitive = "icosphere"\n[[lights]]\n'
                    'kind = "directional"\n')
    assert gs.load_scene(path).size == (28, 28)
    assert gs.render(path, backend="reference").size == (28, 28)
    manifest = tmp_path / "m.jsonl"
    manifest.write_text(json.dumps({"scene": "s.toml", "output": "o.png", "size": 12}) + "\n")
    assert load_manifest(manifest)[0].size == (12, 12)
    for bad in (0, -3, 2.5, True):
        with pytest.raises(gs.SceneError, match="size"):
            gs.render(scene, size=bad, backend="reference")


def test_presets_are_public_with_their_choices_and_did_you_mean():
    gold = gs.preset("gold")
    assert isinstance(gold, gs.Material)
    assert gs.preset("gold", shininess=80).shininess == 80
    assert gs.preset("red plastic", colour="blue").diffuse == gs.preset("blue plastic").diffuse
    with pytest.raises(gs.SceneError) as exc:
        gs.preset("gld")
    text = str(exc.value)
    assert text.startswith("preset: 'gld' is not one of ") and "silver" in text
    assert text.endswith("did you mean 'gold'?")
    with pytest.raises(gs.SceneError, match="did you mean 'silver'"):
        gs.preset("metal", colour="silvr")


@pytest.mark.parametrize("size", [(40, 40), (64, 36), (30, 50)])
def test_a_scene_without_a_camera_is_framed_as_a_scene_file_without_one(tmp_path, size):
    path = tmp_path / "s.toml"
    path.write_text('[[meshes]]\nprimitive = "torus"\n[[lights]]\nkind = "point"\n'
                    'position = [2, 2, 3]\n')
    from_file = gs.render(path, size=size, backend="reference")
    built = gs.Scene(meshes=[gs.torus()], lights=[gs.PointLight(position=(2, 2, 3))])
    assert built.camera_fitted and built.camera == gs.Camera.fit(built.meshes)
    for frame in (gs.render(built, size=size, backend="reference"), gs.render(built, size=size)):
        assert np.array_equal(frame.mask, from_file.mask)
        assert np.abs(frame.color - from_file.color).max() < 1e-4
    moved = built.replace(meshes=[gs.torus(model_matrix=np.diag([3.0, 3, 3, 1]))])
    assert moved.camera_fitted and moved.camera.eye[2] > 2 * built.camera.eye[2]   # refitted
    fixed = gs.Scene(meshes=[gs.torus()], camera=gs.Camera())
    assert not fixed.camera_fitted and fixed.framed((64, 36)) is fixed
    assert gs.Scene().camera == gs.Camera()           # nothing to frame: the default camera


def test_the_other_entry_points_take_n_and_mesh_files(part):
    """The pytest plugin's renderer, gs.advise and gs.view take size=N (and the plugin a mesh
    file, as gs.render does)."""
    from glshade.testing.render import SnapshotRenderer

    snap = SnapshotRenderer("reference", default_size=(8, 8))
    frame = snap.render(part, size=24)
    assert frame.size == (24, 24)
    assert np.array_equal(frame.color, gs.render(part, size=24, backend="reference").color)
    scene = gs.Scene(meshes=[gs.icosphere(1)], lights=[gs.DirectionalLight()])
    assert gs.advise(scene, size=16, shadings=("gouraud",), frames=1).shading == "gouraud"
    assert "iframe" in gs.view(scene, size=40).data        # a notebook's (IPython's) HTML


def test_render_takes_the_clis_studio_options(part, tmp_path):
    """gs.render(path, preset=..., shininess=..., crease_angle=...) is glshade render
    --preset ... --shininess ... --crease-angle ...; a Scene or a scene file refuses them."""
    out = tmp_path / "gold.npy"
    assert main(["render", str(part), "-o", str(out), "--size", "40", "--preset", "gold",
                 "--shininess", "80", "--crease-angle", "30"]) == 0
    frame = gs.render(part, size=40, preset="gold", shininess=80, crease_angle=30)
    assert np.array_equal(frame.color, np.load(out))
    plain = gs.render(part, size=40)
    assert not np.array_equal(frame.color, plain.color)
    with pytest.raises(gs.SceneError, match="'golld' is not one of"):
        gs.render(part, size=40, preset="golld")
    scene = gs.Scene(meshes=[gs.icosphere(1)], lights=[gs.DirectionalLight()])
    with pytest.raises(gs.SceneError, match=r"apply to a mesh file \(gs.render\('part.stl', "
                                            r"preset='gold'\)\)"):
        gs.render(scene, size=16, preset="gold")
    toml = tmp_path / "s.toml"
    toml.write_text('[[meshes]]\nprimitive = "icosphere"\n')
    with pytest.raises(gs.SceneError, match="apply to a mesh file"):
        gs.render(toml, size=16, preset="gold")

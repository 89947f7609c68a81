"""Camera.fit frames meshes of any size anywhere, perspective and orthographic."""
import warnings

import numpy as np
import pytest
import trimesh

import glshade as gs
from glshade.io.scenefile import load_scene

CAPSULE = trimesh.creation.capsule(height=3.0, radius=0.5)   # 4 x 1 x 1 units


def capsule(scale, offset):
    m = np.diag([scale] * 3 + [1.0])
    m[:3, 3] = offset
    return gs.Mesh(CAPSULE.vertices, CAPSULE.faces, model_matrix=m)


def covered(make_renderer, mesh, camera, size=(160, 120)):
    scene = gs.Scene(meshes=[mesh], camera=camera,
                     lights=[gs.DirectionalLight(direction=(-1, -1, -1))])
    return make_renderer(size).render(scene, shading="phong").mask


def framed(mask) -> bool:
    """Covers a fair part of the image and touches none of its borders."""
    edges = mask[0].any() or mask[-1].any() or mask[:, 0].any() or mask[:, -1].any()
    return 0.08 < mask.mean() < 0.6 and not edges


@pytest.mark.parametrize("projection", ["perspective", "orthographic"])
@pytest.mark.parametrize("scale,offset", [(1e-3, (0, 0, 0)), (0.04, (100, 0, 0)),
                                          (1e-3, (1e6, -3e5, 2e5)), (1e6, (3e6, -2e6, 1e6))])
def test_fit_frames_any_scale_anywhere(make_renderer, projection, scale, offset):
    mesh = capsule(scale, offset)
    cam = gs.Camera.fit(mesh, direction=(-1, -0.5, -0.7), projection=projection,
                        aspect=160 / 120)
    mask = covered(make_renderer, mesh, cam)
    assert framed(mask), (mask.mean(), cam)
    # negative control: the default camera does not frame it (and says so when it sees nothing)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", gs.RenderWarning)
        default = covered(make_renderer, mesh, gs.Camera())
    assert not framed(default)
    assert default.any() or any("covers no pixels" in str(w.message) for w in caught)


def test_fit_margin_and_fov_change_the_framing(make_renderer):
    mesh = capsule(1.0, (5, 5, 5))
    tight = covered(make_renderer, mesh, gs.Camera.fit([mesh], margin=0.0, aspect=4 / 3))
    loose = covered(make_renderer, mesh, gs.Camera.fit([mesh], margin=1.0, aspect=4 / 3))
    assert tight.mean() > 2.5 * loose.mean()
    narrow = gs.Camera.fit(mesh, fov_y=10.0)
    wide = gs.Camera.fit(mesh, fov_y=90.0)
    assert narrow.fov_y == 10.0
    assert np.linalg.norm(np.subtract(narrow.eye, narrow.target)) > \
        3 * np.linalg.norm(np.subtract(wide.eye, wide.target))


def test_fit_looks_along_the_direction_even_straight_down():
    mesh = capsule(1.0, (0, 0, 0))
    cam = gs.Camera.fit(mesh, direction=(0, -1, 0))       # parallel to the default up
    view = np.subtract(cam.target, cam.eye)
    assert np.allclose(view / np.linalg.norm(view), (0, -1, 0))
    with pytest.raises(gs.SceneError, match="direction"):
        gs.Camera.fit(mesh, direction=(0, 0, 0))
    with pytest.raises(gs.SceneError, match="meshes"):
        gs.Camera.fit([])


def write_scene(folder, camera_text):
    CAPSULE.export(folder / "part.stl")
    (folder / "s.toml").write_text(camera_text +
        '[[meshes]]\nfile = "part.stl"\nscale = 0.01\ntranslate = [100, 0, 0]\n'
        '[[lights]]\nkind = "directional"\ndirection = [-1, -1, -1]\n')
    return folder / "s.toml"


@pytest.mark.parametrize("camera_text", ["", 'camera = "fit"\n', "[camera]\nfit = true\n",
                                         "[camera]\nfit = true\ndirection = [0, -1, -1]\n"
                                         'projection = "orthographic"\nmargin = 0.2\n'])
def test_scene_files_fit_by_default_and_on_request(make_renderer, tmp_path, camera_text):
    scene = load_scene(write_scene(tmp_path, camera_text)).scene
    mask = make_renderer((160, 120)).render(scene, shading="phong").mask
    assert framed(mask), mask.mean()


def test_scene_file_camera_errors(tmp_path):
    for text, message in (('camera = "fitt"\n', r'camera: expected "fit" or a table'),
                          ("[camera]\nfit = true\neye = [0, 0, 3]\n", r"camera\.eye: unknown"),
                          ("[camera]\nfit = true\ndirection = [0, 0, 0]\n",
                           r"camera\.direction: must not be zero")):
        with pytest.raises(gs.SceneError, match=message):
            load_scene(write_scene(tmp_path, text))
    explicit = load_scene(write_scene(tmp_path, "[camera]\neye = [0, 0, 3]\n")).scene.camera
    assert explicit.eye == (0.0, 0.0, 3.0)


def test_a_fitted_scene_file_frames_the_size_it_is_rendered_at(make_renderer, tmp_path):
    """--size / Renderer size, not a square guess: a tall image still frames a wide part."""
    path = write_scene(tmp_path, "")
    tall = (60, 160)
    mask = make_renderer(tall).render(load_scene(path, tall).scene, shading="phong").mask
    assert framed(mask), mask.mean()
    square_fit = load_scene(path).scene                   # fitted for a square image
    clipped = make_renderer(tall).render(square_fit, shading="phong").mask
    assert clipped[:, 0].any() or clipped[:, -1].any()    # negative control: runs off the sides
    assert framed(make_renderer(tall).render(path, shading="phong").mask)   # Renderer(path)


@pytest.mark.parametrize("field, value, message", [
    ("fov_y", 5e-324, r"camera\.fov_y: must be >= 1e-06"),
    ("near", 5e-324, r"camera\.near: must be >= 1e-30"),
    ("height", 5e-324, r"camera\.height: must be >= 1e-30"),
])
def test_a_frustum_too_small_for_float_arithmetic_is_refused(field, value, message):
    """A denormal fov_y or near (the scene fuzzer's 5e-324) made a NaN projection and an
    empty image; the smallest accepted values still draw."""
    with pytest.raises(gs.SceneError, match=message):
        gs.Camera(**{field: value})
    from glshade.model.camera import MIN_EXTENT, MIN_FOV_Y
    camera = gs.Camera(fov_y=MIN_FOV_Y, near=MIN_EXTENT, depth="reversed")
    scene = gs.Scene(meshes=[gs.cube()], camera=camera, lights=[gs.PointLight((1, 1, 3))])
    frame = gs.render_reference(scene, "phong", (8, 8))
    assert np.isfinite(frame.color).all() and frame.mask.all()

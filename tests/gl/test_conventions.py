"""Image orientation, depth convention, camera-relative precision, MSAA, reference speed."""
import time

import helpers
import numpy as np
import pytest

import glshade as gs
from glshade.plan.transforms import translation

# emissive-only scenes on purpose (silhouettes, coverage, depth order): unlit by design
pytestmark = pytest.mark.filterwarnings("ignore:the scene has no lights")


def _blob_scene(offset):
    cube = gs.cube(0.4, material=gs.Material(emissive=(1, 1, 1), ambient=0, diffuse=0,
                                             specular=0), model_matrix=translation(offset))
    return gs.Scene(meshes=[cube], camera=gs.Camera(eye=(0, 0, 4)))


@pytest.mark.parametrize("backend", ["gl", "reference"])
def test_world_x_is_right_and_y_is_up(renderer, backend):
    for offset, check in [((1.0, 0, 0), lambda r, c: c.mean() > 128 + 40),
                          ((0, 1.0, 0), lambda r, c: r.mean() < 128 - 40)]:
        scene = _blob_scene(offset)
        frame = renderer.render(scene) if backend == "gl" else \
            gs.render_reference(scene, "phong", renderer.size)
        rows, cols = np.nonzero(frame.mask)
        assert len(rows) > 100 and check(rows, cols), offset


def test_pixel_centre_and_tie_rule(make_renderer):
    """Pixel (r, c) samples window (c + 0.5, H - r - 0.5).  A rectangle spanning window
    x 1.5..3.5 and y 6.5..7.5 (image rows 0..1 from the top) has centres exactly on all four
    edges: the left edge and the image-top edge take them (glshade's framebuffer is flipped,
    so llvmpipe's "bottom" edge rule applies to the image's top), the right and image-bottom
    edges do not -- so it covers row 0, columns 1 and 2, on both backends."""
    r = make_renderer((8, 8))
    x0, x1, y0, y1 = -0.625, -0.125, 0.625, 0.875          # ndc = window / 4 - 1
    quad = gs.Mesh([[x0, y0, 0], [x1, y0, 0], [x1, y1, 0], [x0, y1, 0]],
                   [[0, 1, 2], [0, 2, 3]], material=gs.Material(emissive=1))
    scene = gs.Scene(meshes=[quad], camera=gs.Camera(eye=(0, 0, 1), projection="orthographic",
                                                     height=2.0, near=0.5, far=2))
    for frame in (r.render(scene), gs.render_reference(scene, "phong", (8, 8))):
        assert np.argwhere(frame.mask).tolist() == [[0, 1], [0, 2]], frame.backend


def test_depth_is_eye_distance_along_the_view_axis(renderer):
    scene = helpers.scene("ico5", "point")           # unit sphere, eye 3.63 from its centre
    gl = renderer.render(scene, depth=True)
    ref = gs.render_reference(scene, "phong", renderer.size, depth=True)
    assert renderer.render(scene).depth is None          # depth is read only when asked
    eye_dist = np.linalg.norm(scene.camera.eye)
    assert np.isinf(gl.depth[~gl.mask]).all()
    assert gl.depth[gl.mask].min() == pytest.approx(eye_dist - 1.0, abs=2e-3)
    both = gl.mask & ref.mask
    # 24-bit depth at z ~ 2.6 with near 0.5: spacing ~ z^2 / (near * 2^24) ~ 1e-6
    assert np.abs(gl.depth[both] - ref.depth[both]).max() < 1e-4


@pytest.mark.parametrize("offset", [1e4, 1e6])
def test_scene_far_from_origin_renders_as_at_origin(renderer, offset):
    scene = helpers.scene("ico3", "point")
    at_origin = renderer.render(scene, "phong")
    far = renderer.render(helpers.moved(scene, (offset, -0.5 * offset, 0.25 * offset)), "phong")
    report = gs.assert_close(far, at_origin)
    assert report.coverage_mismatches == 0 and report.interior.max <= 1


def test_msaa_is_opt_in_and_smooths_only_edges(make_renderer):
    scene = helpers.scene("ico3", "point")
    aliased = make_renderer((128, 128)).render(scene)
    smooth = make_renderer((128, 128), samples=4).render(scene)
    report = gs.diff(smooth, aliased)
    assert report.interior.max <= 1
    assert report.silhouette.max > 5, "MSAA must blend silhouette pixels with the background"


def test_reference_is_fast_enough_for_tests():
    scene = helpers.scene("ico5", "mixed16")           # 20,480 triangles
    start = time.perf_counter()
    frame = gs.render_reference(scene, "phong", (256, 256))
    seconds = time.perf_counter() - start
    assert frame.mask.sum() > 10000
    assert seconds < 2.0, f"reference took {seconds:.2f} s for 20k triangles at 256x256"


def test_render_convenience_matches_renderer(renderer):
    scene = helpers.scene("torus", "spot")
    once = gs.render(scene, "gouraud", size=renderer.size, backend="gl")
    np.testing.assert_array_equal(once.color, renderer.render(scene, "gouraud").color)
    ref = gs.render(scene, "gouraud", size=renderer.size, backend="reference")
    gs.assert_close(once, ref)


def test_near_plane_clipping_matches(renderer):
    """A plane running from behind the camera to far in front is clipped by the near plane."""
    floor = gs.plane(40.0, 8, material=gs.Material(diffuse=(0.5, 0.6, 0.7)),
                     model_matrix=translation((0, -1, 0)) @ helpers.rotation((1, 0, 0), -np.pi / 2))
    scene = gs.Scene(meshes=[floor], lights=helpers.light_set("point"),
                     camera=gs.Camera(eye=(0, 0, 3), near=0.5, far=15.0))
    gl = renderer.render(scene, "phong")
    ref = gs.render_reference(scene, "phong", renderer.size)
    report = gs.diff(gl, ref)
    # triangles crossing the viewport's sides are clipped by GL with its own arithmetic:
    # coverage may differ by a few pixels there (docs/design.md, The reference rasterizer),
    # shading must not.
    assert report.coverage_mismatches <= 10
    assert report.interior.max <= 1 and report.interior.pixels > 5000

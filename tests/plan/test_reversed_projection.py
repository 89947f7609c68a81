"""Reversed-Z in the plan layer (no GL): the projection maps near to window depth 1 and far to
0 under ZERO_TO_ONE, eye depth inverts window depth in both modes, depth_step follows the
float32 ulp, and the z-fighting warning uses the camera's own depth mode."""
import warnings
from dataclasses import replace

import numpy as np
import pytest

import glshade as gs
from glshade.plan.draws import DepthWarning, plan_draws
from glshade.plan.transforms import (
    depth_step,
    projection_matrix,
    translation,
    view_depth_from_window,
    window_depth,
)

NEAR, FAR = 0.01, 1e4
PROJECTIONS = ("perspective", "orthographic")
MODES = ("standard", "reversed")


def cam(projection="perspective", depth="reversed", near=NEAR, far=FAR):
    return gs.Camera(projection=projection, depth=depth, near=near, far=far)


@pytest.mark.parametrize("projection", PROJECTIONS)
def test_reversed_projection_maps_near_to_one_and_far_to_zero(projection):
    std, rev = (projection_matrix(cam(projection, d), 1.5) for d in MODES)
    assert np.array_equal(rev[[0, 1, 3]], std[[0, 1, 3]])   # only the z row differs
    for d, want in ((NEAR, 1.0), (FAR, 0.0), (3.0, window_depth(cam(projection), 3.0))):
        clip = rev @ np.array([0.2, -0.1, -d, 1.0])
        assert clip[2] / clip[3] == pytest.approx(want, abs=1e-12)
    std_clip = std @ np.array([0.0, 0.0, -NEAR, 1.0])
    assert std_clip[2] / std_clip[3] == pytest.approx(-1.0)   # standard: near -> NDC -1


@pytest.mark.parametrize("projection", PROJECTIONS)
@pytest.mark.parametrize("depth", MODES)
def test_view_depth_inverts_window_depth(projection, depth):
    c = cam(projection, depth)
    z = np.geomspace(NEAR, FAR, 50)
    np.testing.assert_allclose(view_depth_from_window(window_depth(c, z), c), z, rtol=1e-9)
    w = window_depth(c, z)
    assert np.all((w >= -1e-12) & (w <= 1 + 1e-12))
    assert np.all(np.diff(w) < 0) if depth == "reversed" else np.all(np.diff(w) > 0)


def test_depth_step_is_one_float32_ulp_over_the_slope():
    c = cam()
    z = np.geomspace(2 * NEAR, 0.9 * FAR, 40)
    steps = np.array([depth_step(c, x) for x in z])
    assert np.all(steps / z < 1.3e-7)                # at most about 1e-7 z everywhere,
    assert np.all(steps[z < FAR / 2] / z[z < FAR / 2] > 3e-8)   # finer still towards far
    x = 123.0   # by definition: the next float32 window depth, mapped back to eye depth
    w = np.float32(window_depth(c, x))
    back = view_depth_from_window(np.array([w, np.nextafter(w, np.float32(1))]), c)
    assert depth_step(c, x) == pytest.approx(back[0] - back[1], rel=1e-3)
    std = cam(depth="standard")
    assert depth_step(std, x) == pytest.approx(x * x / (NEAR * (2**24 - 1)), rel=1e-5)
    assert depth_step(std, x) / depth_step(c, x) > 5e3     # 24-bit: ~z^2 / near
    ortho = cam("orthographic")
    assert depth_step(ortho, 9000.0) == pytest.approx(
        float(np.spacing(np.float32((FAR - 9000.0) / (FAR - NEAR)))) * (FAR - NEAR))


def test_z_fighting_warning_follows_the_depth_mode():
    mesh = gs.plane(100.0, model_matrix=translation((0, 0, -1000.0)))
    for depth, warns in (("standard", True), ("reversed", False)):
        scene = gs.Scene(meshes=[mesh], camera=gs.Camera(eye=(0, 0, 0), target=(0, 0, -1),
                                                         near=1e-4, far=1e4, depth=depth),
                         lights=[gs.DirectionalLight()])
        with warnings.catch_warnings(record=True) as got:
            warnings.simplefilter("always")
            plan_draws(scene, (64, 64))
        assert any(issubclass(w.category, DepthWarning) for w in got) == warns


def test_camera_depth_is_validated_and_shown():
    with pytest.raises(gs.SceneError, match=r"camera\.depth: 'revresed' is not one of "
                                            r"standard, reversed; did you mean 'reversed'\?"):
        gs.Camera(depth="revresed")
    assert gs.Camera().depth == "standard"
    assert "reversed-Z" in repr(gs.Camera(depth="reversed")) and "reversed" not in repr(gs.Camera())
    fitted = gs.Camera.fit(gs.icosphere(1), depth="reversed")
    assert fitted.depth == "reversed" and fitted.near == gs.Camera.fit(gs.icosphere(1)).near


@pytest.mark.parametrize("projection", PROJECTIONS)
def test_camera_rays_are_the_same_in_both_modes(projection):
    """The analytic oracle unprojects pixels between the near and far planes: the NDC z of
    those planes depends on the depth mode (ndc_near_far), the rays must not."""
    from glshade.accuracy.exact import camera_rays

    c = gs.Camera(eye=(0.3, 0.4, 3.6), projection=projection, near=0.5, far=20.0)
    (o1, d1), (o2, d2) = (camera_rays(x, (16, 12)) for x in (c, replace(c, depth="reversed")))
    np.testing.assert_allclose(o2, o1, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(d2, d1, rtol=1e-9, atol=1e-12)

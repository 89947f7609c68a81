"""Depth: the resolvable gap is stated (transforms.depth_step), holds, and a camera whose
near/far make z-fighting certain gets a warning."""
import warnings

import numpy as np
import pytest

import glshade as gs
from glshade.plan.draws import DepthWarning
from glshade.plan.transforms import depth_step, translation

# emissive-only scenes on purpose (silhouettes, coverage, depth order): unlit by design
pytestmark = pytest.mark.filterwarnings("ignore:the scene has no lights")


def two_planes(z, gap, near, far):
    """A red plane at distance z and a green one `gap` nearer the camera, both facing it."""
    back = gs.plane(0.3 * z, material=gs.Material(emissive=(1, 0, 0), ambient=0, diffuse=0,
                                              specular=0), model_matrix=translation((0, 0, -z)))
    front = gs.plane(0.3 * z, material=gs.Material(emissive=(0, 1, 0), ambient=0, diffuse=0,
                                               specular=0),
                     model_matrix=translation((0, 0, -z + gap)))
    cam = gs.Camera(eye=(0, 0, 0), target=(0, 0, -1), fov_y=10.0, near=near, far=far)
    return gs.Scene(meshes=[back, front], camera=cam)


@pytest.mark.parametrize("z,near,far", [(10.0, 0.1, 100.0), (500.0, 1.0, 1e4)])
def test_gaps_of_four_depth_steps_are_resolved(renderer, z, near, far):
    step = depth_step(gs.Camera(near=near, far=far), z)
    scene = two_planes(z, 4 * step, near, far)
    for frame in (renderer.render(scene), gs.render_reference(scene, "flat", renderer.size)):
        green = frame.color[frame.mask]
        assert frame.mask.sum() > 1000 and np.all(green[:, 1] == 1.0) and np.all(green[:, 0] == 0)


def test_depth_step_matches_the_formula():
    cam = gs.Camera(near=0.1, far=1000.0)
    # docs/design.md: about 6e-5 world units at z = 10 for near 0.1, far 1000, 24 bits
    assert depth_step(cam, 10.0) == pytest.approx(6.0e-5, rel=0.02)
    ortho = gs.Camera(projection="orthographic", near=0.1, far=1000.0)
    assert depth_step(ortho, 10.0) == pytest.approx(999.9 / (2**24 - 1))


def test_hopeless_near_far_warns(renderer):
    scene = two_planes(1000.0, 1.0, 1e-4, 1e4)
    with pytest.warns(DepthWarning, match="z-fight"):
        renderer.render(scene)
    with warnings.catch_warnings():
        warnings.simplefilter("error", DepthWarning)
        renderer.render(two_planes(10.0, 0.1, 0.1, 100.0))   # a sane camera: no warning

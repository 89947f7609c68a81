"""A surface stored twice with opposite winding renders correctly from both sides: as the
single surface lit on both sides, and GL matches the reference (no z-fighting twins)."""
import numpy as np
import pytest
from double_sided_meshes import box, doubled, sheet
from helpers import float_bound

import glshade as gs

SIZE = (96, 96)


def scene_of(mesh, eye, **kwargs):
    light = gs.PointLight(position=tuple(np.asarray(eye) * 1.2 + (0.5, 0.8, 0)),
                          intensity=1.0, attenuation=(1, 0, 0))
    return gs.Scene(meshes=[mesh], lights=[light], ambient=0.1,
                    camera=gs.Camera(eye=eye, target=(0, 0, 0), fov_y=60, near=0.05, far=20),
                    **kwargs)


@pytest.fixture(scope="module")
def small(make_renderer):
    return make_renderer(SIZE)


@pytest.mark.parametrize("eye", [(0.4, 0.5, 3.0), (0.4, 0.5, -3.0)], ids=["front", "back"])
@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_a_doubled_sheet_renders_as_the_sheet_lit_on_both_sides(small, shading, eye):
    pos, faces = sheet()
    doubled_mesh = gs.Mesh.from_trimesh(doubled(pos, faces, interleave=True))
    single = gs.Mesh(pos, faces)
    gl = small.render(scene_of(doubled_mesh, eye), shading)
    ref = gs.render_reference(scene_of(doubled_mesh, eye), shading, SIZE)
    gs.assert_close(gl, ref, max_float_error=float_bound(32.0))
    expected = small.render(scene_of(single, eye, two_sided=True), shading)
    assert gl.mask.sum() > 2000
    covered = gl.mask & expected.mask
    assert np.abs(gl.color - expected.color)[covered].max() < 1e-5
    # lit from the light's side: brighter than ambient alone (0.1 * 0.1) on most pixels
    assert np.median(gl.color[gl.mask].sum(axis=1)) > 0.1


@pytest.mark.parametrize("eye", [(2.0, 1.5, 2.5), (0.2, 0.1, 0.3)], ids=["outside", "inside"])
def test_a_box_stored_double_sided_is_lit_inside_and_out(small, eye):
    pos, faces = box()
    mesh = gs.Mesh.from_trimesh(doubled(pos, faces))
    scene = scene_of(mesh, eye)
    if eye[0] < 1:   # inside: a light inside too
        scene = scene.replace(lights=[gs.PointLight(position=(0.1, 0.2, 0.1),
                                                    attenuation=(1, 0, 0))])
    gl = small.render(scene, "phong")
    ref = gs.render_reference(scene, "phong", SIZE)
    gs.assert_close(gl, ref, max_float_error=float_bound(32.0))
    assert gl.mask.mean() > (0.99 if eye[0] < 1 else 0.08)
    assert np.median(gl.color[gl.mask].sum(axis=1)) > 0.1

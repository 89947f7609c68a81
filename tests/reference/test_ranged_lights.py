"""Lights with a range, GL against the reference, and the default (no range) unchanged bit
for bit: a range of 1e30 compiles the range window in (RANGED 1) and must give exactly the
image of no range on both backends, because the window is then exactly 1 in float32 too."""
import helpers
import numpy as np
import pytest

import glshade as gs


def ranged(scene, r):
    return scene.replace(lights=[x if isinstance(x, gs.DirectionalLight) else
                                 type(x)(**{**x.__dict__, "range": r}) for x in scene.lights])


@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_huge_range_is_bit_identical_to_no_range(renderer, shading):
    scene = helpers.scene("torus", "mixed16")
    huge = ranged(scene, 1e30)
    gl, gl_huge = renderer.render(scene, shading), renderer.render(huge, shading)
    assert not gl.keys[0].ranged and gl_huge.keys[0].ranged
    assert np.array_equal(gl.color, gl_huge.color) and np.array_equal(gl.mask, gl_huge.mask)
    ref = gs.render_reference(scene, shading, renderer.size)
    ref_huge = gs.render_reference(huge, shading, renderer.size)
    assert np.array_equal(ref.color, ref_huge.color)


@pytest.mark.parametrize("model", ["phong", "blinn"])
@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_ranged_lights_match_the_reference(renderer, shading, model):
    """Ranges of 2.5 .. 4.5 from lights 2 .. 5 units away: the range spheres cut the mesh."""
    scene = helpers.scene("torus", "mixed16", model=model)
    lights = [x if isinstance(x, gs.DirectionalLight) else
              type(x)(**{**x.__dict__, "range": 2.5 + i % 3})
              for i, x in enumerate(scene.lights)]
    scene = scene.replace(lights=lights + [gs.PointLight(position=(0.0, 0.3, 1.6), range=1.2,
                                                         intensity=(0.8, 0.7, 0.3))])
    gl = renderer.render(scene, shading)
    ref = gs.render_reference(scene, shading, renderer.size)
    assert gl.keys == ref.keys and gl.keys[0].ranged
    gs.assert_close(gl, ref, max_float_error=3e-5 + 1e-7 * 32)
    plain = renderer.render(ranged(scene, None), shading)
    assert np.abs(plain.color - gl.color).max() > 0.05, "the ranges must show"


def test_light_out_of_range_is_culled_and_changes_nothing(renderer):
    scene = helpers.scene("ico3", "point")
    far = gs.PointLight(position=(0.0, 0.0, 6.5), intensity=5.0, range=4.5)
    both = scene.replace(lights=list(scene.lights) + [far])
    frame = renderer.render(both)
    assert frame.keys[0].n_point == 1 and not frame.keys[0].ranged
    everything = renderer.render(both, light_threshold=0.0)     # threshold 0 keeps every light
    assert everything.keys[0].n_point == 2 and everything.keys[0].ranged
    gs.assert_close(frame, everything)
    assert np.array_equal(frame.color, everything.color), "out of range adds exactly 0"
    reaching = both.replace(lights=list(scene.lights) + [gs.PointLight(
        position=(0.0, 0.0, 6.5), intensity=5.0, range=6.0)])
    assert renderer.render(reaching).keys[0].n_point == 2
    assert np.array_equal(frame.color, renderer.render(scene).color)

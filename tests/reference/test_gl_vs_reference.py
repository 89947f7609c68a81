"""GL vs float64 NumPy reference over the core matrix, to the accuracy targets (docs/design.md).

3 shadings x 2 specular models x 4 light sets x 6 meshes x 2 projections.  Each case
asserts: interior max 1 level with <= 0.05 % of interior pixels at 1 level, silhouette max 1,
coverage identical (all these meshes lie inside the viewport), float error on interior pixels
<= helpers.float_bound(ns) = 3e-5 + 1e-6 * ns (docs/float-error.md: on the knot mesh a few single
pixels reach 2.8e-5 at ns = 32, llvmpipe's varying interpolation error amplified by the
highlight's slope; the ns term is pow's slope times the float32 error of its base.  The
accuracy report gives the measured maximum per shading.)
"""
import helpers
import pytest

import glshade as gs

SHADINGS = ("flat", "gouraud", "phong")
MODELS = ("phong", "blinn")
LIGHTS = ("point", "directional", "spot", "mixed16")
MESHES = ("ico1", "ico3", "ico5", "cube", "torus", "file")
PROJECTIONS = ("perspective", "orthographic")
NS = 32.0


def float_tolerance(ns):
    return helpers.float_bound(ns)


@pytest.mark.parametrize("projection", PROJECTIONS)
@pytest.mark.parametrize("mesh", MESHES)
@pytest.mark.parametrize("lights", LIGHTS)
@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("shading", SHADINGS)
def test_gl_matches_reference(renderer, shading, model, lights, mesh, projection):
    scene = helpers.scene(mesh, lights, projection, model, ns=NS)
    gl = renderer.render(scene, shading)
    ref = gs.render_reference(scene, shading, renderer.size)
    assert gl.mask.sum() > 2000, "the mesh must cover a meaningful part of the image"
    report = gs.assert_close(gl, ref, max_float_error=float_tolerance(NS))
    assert report.interior.pixels > 1000
    assert gl.keys == ref.keys


@pytest.mark.parametrize("shading", SHADINGS)
def test_per_vertex_colors_emissive_and_two_sided(renderer, shading):
    import numpy as np

    base = helpers.mesh("torus")
    rng = np.random.default_rng(3)
    colored = gs.Mesh(base.positions, base.faces, base.normals,
                      colors=rng.uniform(0.2, 1.0, (len(base.positions), 3)),
                      material=gs.Material(emissive=(0.05, 0.0, 0.1), specular=(0.5,) * 3,
                                           shininess=20.0),
                      model_matrix=helpers.rotation((1, 0, 0), 0.4))
    # an open quad seen from behind exercises two-sided lighting
    quad = gs.plane(1.5, 4, material=gs.Material(diffuse=(0.2, 0.8, 0.3)),
                    model_matrix=(helpers.translation((0, -0.9, 0.4))
                                  @ helpers.rotation((1, 0, 0), -1.9)))
    for two_sided in (False, True):
        scene = gs.Scene(meshes=[colored, quad], lights=helpers.light_set("mixed16"),
                         camera=helpers.camera("perspective"), two_sided=two_sided)
        gl = renderer.render(scene, shading)
        ref = gs.render_reference(scene, shading, renderer.size)
        gs.assert_close(gl, ref, max_float_error=float_tolerance(20.0))
        assert all(k.two_sided == two_sided and k.emissive for k in gl.keys[:1])


# ---- 8-bit frames from GL: the RGBA8 target against the float frame ---------------



@pytest.mark.parametrize("projection", PROJECTIONS)
@pytest.mark.parametrize("mesh", MESHES)
@pytest.mark.parametrize("lights", LIGHTS)
@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("shading", SHADINGS)
def test_uint8_frame_equals_quantised_float_frame(renderer, shading, model, lights, mesh,
                                                  projection):
    """GL's own float -> unorm8 conversion equals Frame.to_uint8() bit for bit; sRGB targets
    encode within one level of glshade's float64 sRGB encoding."""
    import numpy as np

    scene = helpers.scene(mesh, lights, projection, model, ns=NS)
    f = renderer.render(scene, shading)
    u = renderer.render(scene, shading, dtype="uint8")
    assert u.color.dtype == np.uint8 and u.color.shape == f.color.shape
    np.testing.assert_array_equal(u.color, f.to_uint8())
    np.testing.assert_array_equal(u.mask, f.mask)
    s = renderer.render(scene, shading, dtype="uint8", srgb=True)
    off = np.abs(s.color.astype(np.int16) - f.to_uint8(srgb=True))
    assert off.max() <= 1   # llvmpipe encodes sRGB approximately (see README, 8-bit frames)
    np.testing.assert_array_equal(s.mask, f.mask)

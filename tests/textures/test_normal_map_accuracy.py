"""GL (llvmpipe) against the reference where texel coordinates decide: normal maps under a
highlight and random-texel maps magnified about 4x, within the accuracy targets in float and
8-bit frames.  The reference reproduces GL's float32 texture coordinates
(glshade.reference.attributes); with float64 coordinates the trial's quad was 2 levels off
(float error 1.7 levels) where u W 256 lay within 0.019 of a rounding boundary of llvmpipe's
8.8 fixed-point filter coordinate."""
import numpy as np
import pytest
from texture_scenes import lit, normal_mapped_quad, sine_normals, sphere, texels

import glshade as gs

#: float |GL - reference| allowed, in 8-bit levels: float32 shading arithmetic only (measured
#: 0.002); a texel coordinate on the wrong side of a fixed-point boundary costs up to 2 levels
FLOAT_LEVELS = 0.01


def check(gl, ref, srgb=False):
    """assert_close with glshade's targets, plus the float error bound on float frames."""
    report = gs.assert_close(gl, ref, srgb=srgb)
    if report.float_max_interior is not None:
        assert report.float_max_interior * 255 <= FLOAT_LEVELS, report.float_max_interior * 255
    return report


@pytest.fixture(scope="module")
def gl256(make_renderer):
    return make_renderer((256, 256))


def test_the_trials_normal_mapped_quad(gl256):
    scene = normal_mapped_quad()
    gl, ref = gl256.render(scene, "phong"), gs.render_reference(scene, "phong", 256)
    assert np.array_equal(gl.mask, ref.mask)
    check(gl, ref)
    check(gl, ref, srgb=True)                      # the same float frames, sRGB-encoded
    assert ref.ambiguous[ref.mask].mean() < 0.002  # no pixel excluded for its texel coordinate


def test_the_quad_close_up_where_gl_clips_it(gl256):
    """The quad filling the view: most of its triangles reach past the view volume and GL
    draws the clipper's fan; the reference interpolates the same new vertices (float64
    coordinates there: 1.5 levels of float error, 2 levels in 8 bits)."""
    scene = normal_mapped_quad()
    scene = gs.Scene(meshes=scene.meshes, lights=scene.lights,
                     camera=gs.Camera(eye=(0.2, -0.3, 0.9), target=(0, 0, 0), up=(0, 1, 0)))
    gl, ref = gl256.render(scene, "phong"), gs.render_reference(scene, "phong", 256)
    assert ref.mask.all()
    check(gl, ref)


@pytest.mark.parametrize("srgb", [False, True])
def test_a_normal_mapped_sphere(make_renderer, srgb):
    """Phong with a sinusoidal normal map on a sphere: float frames compared in linear levels,
    and their sRGB encodings (the 8-bit sRGB output of glshade render) in sRGB levels (with
    float64 texture coordinates: 0.73 levels of float error, 5 px at 1 level)."""
    material = gs.Material(diffuse=0.6, specular=0.5, shininess=40,
                           normal_map=gs.Texture(sine_normals(128, 8, 0.55), colorspace="linear"))
    scene = lit(sphere(material, 32))
    gl = make_renderer((160, 160)).render(scene, "phong")
    ref = gs.render_reference(scene, "phong", 160)
    assert ref.keys[0].normal_map
    check(gl, ref, srgb=srgb)


@pytest.mark.parametrize("colorspace", ["srgb", "linear"])
def test_noise_maps_magnified_4x_in_8_bit_frames(make_renderer, colorspace):
    """A 32x32 random-texel map over a 160 px quad (4-5 px per texel), both 8-bit paths of
    llvmpipe's sampler (sRGB: float filter; linear: 8-bit fixed point); 8-bit frames from
    GL's own RGBA8 target against the reference's, and the float frames."""
    pos = np.array([[-1, -1, 0], [1, -1, -0.3], [1, 1, -0.3], [-1, 1, 0]], float)
    uvs = np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
    renderer = make_renderer((160, 160))
    worst = 0.0
    for seed in range(3):
        texture = gs.Texture(texels(seed), colorspace=colorspace)
        mesh = gs.Mesh(pos, [[0, 1, 2], [0, 2, 3]], uvs=uvs,
                       material=gs.Material(diffuse_map=texture, specular=0.3), name="noise quad")
        scene = gs.Scene(meshes=[mesh], lights=[gs.PointLight(position=(1.5, 1.0, 3.0))])
        check(renderer.render(scene, "phong", dtype="uint8"),
              gs.render_reference(scene, "phong", 160, dtype="uint8"))
        report = check(renderer.render(scene, "phong"), gs.render_reference(scene, "phong", 160))
        worst = max(worst, report.fraction_interior_at_1)
    assert worst < 0.0005

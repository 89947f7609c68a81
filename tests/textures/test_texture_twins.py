"""GL (llvmpipe) against the reference on textured scenes: nearest, bilinear and trilinear
within the accuracy targets (interior max 1 level, coverage identical; docs/design.md,
llvmpipe's texture sampling)."""
import numpy as np
import pytest
from texture_scenes import all_maps, differences, lit, sphere, texels, tilted_quad

import glshade as gs

SIZE = 96


@pytest.fixture(scope="module")
def gl(make_renderer):
    return make_renderer((SIZE, SIZE))


@pytest.mark.parametrize("filter", ["nearest", "bilinear", "trilinear"])
@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_all_maps_on_a_sphere(gl, filter, shading):
    scene = lit(sphere(all_maps(filter)))
    ref = gs.render_reference(scene, shading, SIZE)
    frame = gl.render(scene, shading)
    assert np.array_equal(frame.mask, ref.mask)
    d = differences(frame, ref)
    assert ref.keys[0].diffuse_map and ref.keys[0].normal_map == (shading == "phong")
    # GL's float32 texture coordinates reproduced: 0.001 levels (float64 ones put the normal
    # map's fixed-point weights across rounding boundaries: 0.41 levels under the highlight)
    assert d.max() <= 0.02


@pytest.mark.parametrize("wrap", ["repeat", "clamp", "mirror"])
@pytest.mark.parametrize("colorspace", ["srgb", "linear", "float"])
@pytest.mark.parametrize("filter", ["nearest", "bilinear", "trilinear"])
def test_wrap_modes_and_colour_spaces(gl, wrap, colorspace, filter):
    side = 128 if filter == "trilinear" else 16     # minified: several mip levels in view
    image = texels(5, side)
    if colorspace == "float":       # an RGBA32F texture: linear values, filtered in float
        image, colorspace = image / 255.0 * 1.5, "linear"
    texture = gs.Texture(image, colorspace=colorspace, wrap=wrap, filter=filter)
    scene = lit(tilted_quad(gs.Material(diffuse_map=texture, ambient=0.3)))
    ref = gs.render_reference(scene, "phong", SIZE)
    frame = gl.render(scene, "phong")
    assert np.array_equal(frame.mask, ref.mask)
    # sRGB: llvmpipe's approximate decode reproduced (the exact curve is 0.26 levels off);
    # linear 8-bit: its fixed-point filter at GL's float32 texture coordinates (float64 ones
    # cross rounding boundaries of the 8.8 fixed point: 0.65 levels)
    d = differences(frame, ref)
    assert d.max() <= 0.02


def test_the_texture_shows(gl):
    """A texture changes the image (and the reference follows it): the same scene without
    the map differs by far more than a level."""
    textured = lit(sphere(gs.Material(diffuse_map=gs.Texture(texels(1)))))
    plain = lit(sphere(gs.Material()))
    a, b = gl.render(textured, "phong"), gl.render(plain, "phong")
    assert (np.abs(a.color - b.color) * 255).max() > 50


def test_v_zero_is_the_bottom_row(gl):
    """Texture coordinate v = 0 reads the image's bottom row (row H - 1), in both backends."""
    image = np.zeros((2, 1, 3), np.uint8)
    image[1] = 255                                  # bottom row white, top row black
    texture = gs.Texture(image, filter="nearest")
    pos = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float)
    uvs = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    mesh = gs.Mesh(pos, [[0, 1, 2], [0, 2, 3]], uvs=uvs,
                   material=gs.Material(diffuse_map=texture, ambient=1.0, diffuse=0.0,
                                        specular=0.0))
    cam = gs.Camera(eye=(0, 0, 2), target=(0, 0, 0), up=(0, 1, 0), projection="orthographic",
                    height=2.0)
    scene = gs.Scene(meshes=[mesh], ambient=1.0, camera=cam)   # the texel alone: ka c Ia
    with pytest.warns(gs.RenderWarning, match="no lights"):
        frames = (gl.render(scene, "phong"), gs.render_reference(scene, "phong", SIZE))
    for frame in frames:
        assert frame.color[SIZE - 4, SIZE // 2, 0] == pytest.approx(1.0, abs=1e-3)
        assert frame.color[3, SIZE // 2, 0] == pytest.approx(0.0, abs=1e-3)


@pytest.mark.parametrize("shading", ["flat", "gouraud"])
def test_a_diffuse_map_without_specular_or_emission(gl, shading):
    """shade_parts' added part is exactly 0 then, and neither twin computes it."""
    material = gs.Material(diffuse_map=gs.Texture(texels(4)), specular=0.0)
    scene = lit(sphere(material))
    key = gs.variant_key(scene, scene.meshes[0], shading)
    assert key.split_lighting and not key.specular and not key.emissive
    ref = gs.render_reference(scene, shading, SIZE)
    frame = gl.render(scene, shading)
    assert np.array_equal(frame.mask, ref.mask)
    assert differences(frame, ref).max() <= 0.02

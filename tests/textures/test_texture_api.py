"""The Python side of textures: Texture.from_file, uint16 and other integer texels,
case-insensitive options, and the built-in primitives' texture coordinates."""
import io

import numpy as np
import pytest
import trimesh
from PIL import Image

import glshade as gs
from glshade.model.texture import srgb_decode

TEXELS = np.random.default_rng(5).integers(0, 256, (6, 8, 3), dtype=np.uint8)


def test_texture_from_file_reads_png_and_jpeg_through_the_budgeted_decoder(tmp_path):
    Image.fromarray(TEXELS).save(tmp_path / "c.png")
    texture = gs.Texture.from_file(tmp_path / "c.png", wrap="clamp", filter="nearest")
    assert np.array_equal(texture.image, TEXELS) and texture.name == "c.png"
    assert (texture.colorspace, texture.wrap, texture.filter) == ("srgb", "clamp", "nearest")
    Image.fromarray(TEXELS).save(tmp_path / "c.jpg")
    assert gs.Texture.from_file(str(tmp_path / "c.jpg"), colorspace="linear").size == (8, 6)
    with pytest.raises(gs.SceneError, match=r"nope.png: no such image file"):
        gs.Texture.from_file(tmp_path / "nope.png")
    (tmp_path / "c.gif").write_bytes(b"GIF89a" + b"\0" * 32)
    with pytest.raises(gs.SceneError, match=r"c.gif: not a PNG or JPEG"):
        gs.Texture.from_file(tmp_path / "c.gif")
    with pytest.raises(gs.SceneError, match=r"image: .*use Texture.from_file\(path\)"):
        gs.Texture(str(tmp_path / "c.png"))


def test_a_sixteen_bit_png_keeps_its_precision(tmp_path):
    grey = (np.arange(48, dtype=np.uint16) * 1365).reshape(6, 8)
    out = io.BytesIO()
    Image.fromarray(grey).save(out, format="PNG")
    (tmp_path / "g.png").write_bytes(out.getvalue())
    texture = gs.Texture.from_file(tmp_path / "g.png", colorspace="linear")
    assert texture.image.dtype == np.float32 and texture.colorspace == "linear"
    assert np.allclose(texture.image[..., 1], grey / 65535.0, atol=1e-7)


def test_uint16_texels_are_scaled_and_other_integers_refused():
    white = gs.Texture(np.full((4, 4, 3), 65535, np.uint16), colorspace="linear")
    assert white.image.dtype == np.float32 and white.image.max() == 1.0
    half = gs.Texture(np.full((2, 2, 3), 32768, np.uint16))           # sRGB: decoded
    assert half.colorspace == "linear"
    assert half.image[0, 0, 0] == pytest.approx(srgb_decode(32768 / 65535), abs=1e-7)
    for dtype in (np.int64, np.int32, np.uint32, np.int8, np.int16):
        with pytest.raises(gs.SceneError, match=r"^image: integer texels must be uint8 .* or "
                                                r"uint16"):
            gs.Texture(np.full((4, 4, 3), 3, dtype), colorspace="linear")
    with pytest.raises(gs.SceneError, match="^image: expected uint8, uint16 or float"):
        gs.Texture(np.zeros((2, 2, 3), bool))


def test_texture_options_are_case_insensitive_and_typos_get_a_suggestion():
    texture = gs.Texture(TEXELS, colorspace="sRGB", wrap="Clamp", filter="TRILINEAR")
    assert (texture.colorspace, texture.wrap, texture.filter) == ("srgb", "clamp", "trilinear")
    with pytest.raises(gs.SceneError, match=r"colorspace: 'srbg' .*did you mean 'srgb'\?"):
        gs.Texture(TEXELS, colorspace="srbg")
    with pytest.raises(gs.SceneError, match=r"filter: .*did you mean 'nearest'\?"):
        gs.Texture(TEXELS, filter="neerest")


PRIMITIVES = {"plane": lambda: gs.plane(2.0, 3), "cube": lambda: gs.cube(),
              "uv_sphere": lambda: gs.uv_sphere(12, 6), "torus": lambda: gs.torus(1.0, 0.35, 12, 8)}


@pytest.mark.parametrize("name", sorted(PRIMITIVES))
def test_primitives_have_texture_coordinates_without_seam_jumps(name):
    mesh = PRIMITIVES[name]()
    uv = mesh.uvs
    assert uv is not None and uv.shape == (len(mesh.positions), 2)
    assert uv.min() >= 0.0 and uv.max() <= 1.0 + 1e-12
    assert np.allclose(uv.min(axis=0), 0.0) and np.allclose(uv.max(axis=0), 1.0)
    span = np.ptp(uv[mesh.faces], axis=1)         # no face wraps round the seam
    assert span.max() <= (1.0 if name == "cube" else 0.5)
    assert mesh.with_material(gs.Material(diffuse_map=gs.Texture(TEXELS))).uvs is not None


def test_the_plane_and_cube_faces_span_the_image_upright():
    plane = gs.plane(2.0, 1)
    assert np.allclose(plane.uvs, (plane.positions[:, :2] + 1.0) / 2.0)
    cube = gs.cube(2.0)
    front = np.flatnonzero(cube.normals[:, 1] < -0.5)        # the -y face, seen from -y
    p, uv = cube.positions[front], cube.uvs[front]
    assert np.allclose(uv[:, 0], (p[:, 0] + 1) / 2) and np.allclose(uv[:, 1], (p[:, 2] + 1) / 2)


def old_style(primitive: gs.Mesh, tm) -> gs.Mesh:
    """The primitive as glshade built it before it had uvs: the trimesh vertices, shared
    across the seam, with the same analytic normals."""
    p = np.asarray(tm.vertices, dtype=np.float64)
    seamless = {tuple(x): i for i, x in enumerate(p)}
    index = np.array([seamless[tuple(x)] for x in primitive.positions])
    normals = np.zeros_like(p)
    normals[index] = primitive.normals
    return gs.Mesh(p, index[primitive.faces], normals=normals, name=primitive.name)


def test_seam_duplicates_share_position_and_normal_so_untextured_images_are_unchanged():
    sphere = gs.uv_sphere(12, 6)
    tm = trimesh.creation.uv_sphere(radius=1.0, count=[6, 12])
    tm.merge_vertices()
    assert len(sphere.positions) > len(tm.vertices)          # the seam is split
    before = old_style(sphere, tm)
    seam = np.flatnonzero(np.isclose(sphere.uvs[:, 0], 1.0))
    assert len(seam) > 0
    twins = [np.flatnonzero(np.all(sphere.positions == sphere.positions[i], axis=1))
             for i in seam]
    assert all(len(t) >= 2 and np.ptp(sphere.normals[t], axis=0).max() == 0 for t in twins)
    scene = gs.Scene(meshes=[sphere], lights=[gs.PointLight(position=(3.0, -0.5, 2.0))],
                     camera=gs.Camera(eye=(3.0, 0.4, 1.0)))        # looking at the seam
    with gs.Renderer(40) as r:
        for mode in ("flat", "gouraud", "phong"):
            now = r.render(scene, mode)
            then = r.render(gs.Scene(meshes=[before], lights=scene.lights,
                                     camera=scene.camera), mode)
            assert np.array_equal(now.color, then.color), mode


def test_the_icosphere_has_no_uvs_and_the_error_says_which_primitives_do():
    ico = gs.icosphere(1).with_material(gs.Material(diffuse_map=gs.Texture(TEXELS)))
    assert ico.uvs is None
    with pytest.raises(gs.SceneError, match=r"meshes\[0\]\.uvs: .*use a primitive that has "
                                            r"them \(plane, cube, uv_sphere, torus; "
                                            r"icosphere has none\)"):
        gs.Scene(meshes=[ico])

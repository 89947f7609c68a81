"""Texture maps from mesh files (OBJ + MTL ``map_Kd`` / ``norm``, glTF ``baseColorTexture`` in
a GLB and in a .gltf with an external image): read as PNG / JPEG from the mesh file's folder
only, within a pixel budget checked before decoding, drawn with GL matching the reference."""
import io
import json
import struct
import warnings
import zlib

import numpy as np
import pytest
import trimesh
from PIL import Image

import glshade as gs
from glshade.io.filetextures import decode_texture
from glshade.io.meshfile import load_meshes

QUAD_OBJ = ("mtllib m.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
            "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl tex\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n")


def png_bytes(texels: np.ndarray) -> bytes:
    out = io.BytesIO()
    Image.fromarray(texels).save(out, format="PNG")
    return out.getvalue()


def bomb_png(width: int, height: int) -> bytes:
    """A tiny PNG whose header claims width x height texels (a decompression bomb)."""
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + \
            struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + \
        chunk(b"IDAT", zlib.compress(b"\0" * 64)) + chunk(b"IEND", b"")


TEXELS = np.random.default_rng(3).integers(0, 256, (8, 8, 3), dtype=np.uint8)


def textured_obj(folder, image_name="t.png", image=None, extra=""):
    (folder / "m.mtl").write_text(f"newmtl tex\nKd 1 1 1\nKa 0.2 0.2 0.2\nmap_Kd {image_name}\n"
                                  + extra)
    (folder / "q.obj").write_text(QUAD_OBJ)
    if image is not None:
        (folder / image_name).write_bytes(image)
    return folder / "q.obj"


def render_both(mesh, size=64):
    scene = gs.Scene(meshes=[mesh], lights=[gs.PointLight(position=(0.5, 0.5, 3.0))])
    with gs.Renderer(size) as r:
        gl = r.render(scene, "phong")
    return gl, gs.render_reference(scene, "phong", size)


def test_an_obj_map_kd_is_drawn_and_matches_the_reference(tmp_path):
    [mesh] = load_meshes(textured_obj(tmp_path, image=png_bytes(TEXELS)))
    texture = mesh.material.diffuse_map
    assert texture is not None and texture.size == (8, 8) and texture.colorspace == "srgb"
    assert np.array_equal(texture.image, TEXELS)
    assert mesh.uvs is not None
    gl, ref = render_both(mesh)
    assert np.array_equal(gl.mask, ref.mask)
    inner = ref.mask & ~ref.ambiguous
    assert (np.abs(gl.color - ref.color)[inner] * 255).max() <= 1.0
    # and the texture shows: the texels' spread survives into the image
    assert np.ptp(gl.color[gl.mask][:, 0]) > 0.3


def test_a_glb_base_colour_texture_is_drawn(tmp_path):
    box = trimesh.creation.box()
    uv = box.vertices[:, :2] * 0.5 + 0.5
    material = trimesh.visual.material.PBRMaterial(
        name="painted", baseColorTexture=Image.fromarray(TEXELS), metallicFactor=0.0)
    box.visual = trimesh.visual.TextureVisuals(uv=uv, material=material)
    path = tmp_path / "box.glb"
    path.write_bytes(box.export(file_type="glb"))
    [mesh] = load_meshes(path)
    texture = mesh.material.diffuse_map
    assert texture is not None and np.array_equal(texture.image[..., :3], TEXELS)
    assert mesh.uvs is not None and mesh.material.diffuse == pytest.approx((1.0, 1.0, 1.0))


def test_a_gltf_image_outside_the_folder_is_refused_in_one_line(tmp_path):
    inner = tmp_path / "model"
    inner.mkdir()
    (tmp_path / "secret.png").write_bytes(png_bytes(TEXELS))
    path = textured_obj(inner, image_name="../secret.png")
    with pytest.warns(gs.MeshWarning) as caught:
        [mesh] = load_meshes(path)
    assert mesh.material.diffuse_map is None
    lines = [str(w.message) for w in caught]
    assert any("diffuse_map not drawn" in s and "climbs out" in s and "\n" not in s
               for s in lines), lines


def test_a_decompression_bomb_is_refused_before_decoding(tmp_path):
    bomb = bomb_png(40000, 40000)       # 1.6 G texels claimed, 100 bytes stored
    with pytest.raises(gs.SceneError, match=r"^b.png: 40000x40000 texels is over the texture "
                                            r"budget .*not decoded"):
        decode_texture(bomb, "b.png")
    path = textured_obj(tmp_path, image_name="b.png", image=bomb)
    with pytest.warns(gs.MeshWarning, match="b.png: 40000x40000 texels is over"):
        [mesh] = load_meshes(path)
    assert mesh.material.diffuse_map is None


def test_only_png_and_jpeg_are_read(tmp_path):
    with pytest.raises(gs.SceneError, match="t.gif: not a PNG or JPEG"):
        decode_texture(b"GIF89a" + b"\0" * 32, "t.gif")
    jpeg = io.BytesIO()
    Image.fromarray(TEXELS).save(jpeg, format="JPEG")
    assert decode_texture(jpeg.getvalue(), "t.jpg").size == (8, 8)
    with pytest.raises(gs.SceneError, match="t.png: a PNG that cannot be decoded"):
        decode_texture(png_bytes(TEXELS)[:60], "t.png")


def test_an_obj_normal_map_is_linear_and_uvless_maps_are_dropped(tmp_path):
    flat = np.full((4, 4, 3), (128, 128, 255), np.uint8)
    (tmp_path / "n.png").write_bytes(png_bytes(flat))
    path = textured_obj(tmp_path, image=png_bytes(TEXELS), extra="norm n.png\n")
    [mesh] = load_meshes(path)
    assert mesh.material.normal_map.colorspace == "linear"
    (tmp_path / "q.obj").write_text(QUAD_OBJ.replace("/1", "").replace("/2", "")
                                    .replace("/3", "").replace("/4", ""))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        [plain] = load_meshes(tmp_path / "q.obj")
    assert not plain.material.maps
    assert any("no texture coordinates; drawn untextured" in str(w.message) for w in caught)


def test_gltf_samplers_choose_wrap_and_filter():
    from glshade.io.filetextures import gltf_texture_refs

    doc = {"materials": [{"name": "m", "pbrMetallicRoughness": {"baseColorTexture":
                                                                 {"index": 0},
                                                                 "metallicFactor": 0},
                          "normalTexture": {"index": 1}}],
           "textures": [{"source": 0, "sampler": 0}, {"source": 1}],
           "samplers": [{"wrapS": 33071, "magFilter": 9728}]}
    refs, notes = gltf_texture_refs(json.loads(json.dumps(doc)))
    assert notes == []
    assert refs == {"m": {"diffuse_map": (0, "srgb", "clamp", "nearest"),
                          "normal_map": (1, "linear", "repeat", "bilinear")}}


def test_a_scene_file_draws_the_obj_texture_and_drops_uvless_maps(tmp_path):
    textured_obj(tmp_path, image=png_bytes(TEXELS))
    (tmp_path / "s.toml").write_text('[[meshes]]\nfile = "q.obj"\n\n[[lights]]\n'
                                     'kind = "point"\nposition = [0, 0, 3]\n')
    [mesh] = gs.load_scene(tmp_path / "s.toml").scene.meshes
    assert mesh.material.diffuse_map is not None and mesh.uvs is not None
    (tmp_path / "q.obj").write_text(QUAD_OBJ.replace("/1", "").replace("/2", "")
                                    .replace("/3", "").replace("/4", ""))
    with pytest.warns(gs.MeshWarning, match="no texture coordinates; drawn untextured"):
        [plain] = gs.load_scene(tmp_path / "s.toml").scene.meshes
    assert not plain.material.maps

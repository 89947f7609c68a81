"""A glTF material's metallic-roughness texture (and a base colour texture on a partly
metallic surface) baked onto the Phong model per texel (glshade.io.gltfpbr): the maps' values
are the glTF mapping at each texel, GL matches the reference, and a material that needs no
baking keeps the file's own sRGB texture."""
import io
import json

import numpy as np
import pytest
import trimesh
from PIL import Image

import glshade as gs
from glshade.io.meshfile import load_meshes
from glshade.model.texture import srgb_decode, srgb_encode

BASE = np.random.default_rng(11).integers(0, 256, (8, 8, 3), dtype=np.uint8)


def _levels(linear: np.ndarray) -> np.ndarray:
    """8-bit sRGB levels of linear values: what a baked map of 8-bit textures holds."""
    return np.round(srgb_encode(np.clip(linear, 0, 1)) * 255).astype(np.uint8)


def _png(texels: np.ndarray) -> bytes:
    out = io.BytesIO()
    Image.fromarray(texels).save(out, format="PNG")
    return out.getvalue()


def _metal_rough(shape=(8, 8), split=4):
    """Blue (metallic) 255 on the left ``split`` columns, 0 on the right; green (roughness)
    a ramp 64..192 by column."""
    mr = np.zeros(shape + (3,), np.uint8)
    mr[:, :split, 2] = 255
    mr[..., 1] = np.linspace(64, 192, shape[1]).astype(np.uint8)[None, :]
    return mr


def _gltf(tmp_path, pbr: dict, images: dict):
    """A .gltf quad (TEXCOORD_0 over [0, 1]^2) with material ``pbr`` (pbrMetallicRoughness;
    texture references name the keys of ``images``, written as PNG files)."""
    quad = trimesh.Trimesh([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]],
                           [[0, 1, 2], [0, 2, 3]], process=False)
    quad.visual = trimesh.visual.TextureVisuals(
        uv=[[0, 0], [1, 0], [1, 1], [0, 1]],
        material=trimesh.visual.material.PBRMaterial(name="m", baseColorTexture=Image.fromarray(
            BASE), metallicFactor=0.0))
    files = quad.export(file_type="gltf")
    doc = json.loads(files["model.gltf"])
    names = list(images)
    doc["images"] = [{"uri": f"{n}.png"} for n in names]
    doc["textures"] = [{"source": i} for i in range(len(names))]
    refs = {k: {"index": names.index(v)} for k, v in pbr.items() if isinstance(v, str)}
    doc["materials"][0]["pbrMetallicRoughness"] = {
        **{k: v for k, v in pbr.items() if not isinstance(v, str)}, **refs}
    for name, texels in images.items():   # texels, or a PNG's bytes
        (tmp_path / f"{name}.png").write_bytes(texels if isinstance(texels, bytes)
                                               else _png(texels))
    for file_name, data in files.items():
        if file_name != "model.gltf":
            (tmp_path / file_name).write_bytes(data)
    (tmp_path / "model.gltf").write_text(json.dumps(doc))
    return tmp_path / "model.gltf"


def _check_gl_matches_reference(mesh, size=64):
    scene = gs.Scene(meshes=[mesh], lights=[gs.PointLight(position=(0.4, 0.3, 2.5))])
    with gs.Renderer(size) as r:
        gl = r.render(scene, "phong")
    report = gs.assert_close(gl, gs.render_reference(scene, "phong", size))
    return gl, report


def test_a_metallic_roughness_texture_gives_per_texel_diffuse_and_specular(tmp_path):
    colour = [0.9, 0.8, 0.7, 1.0]
    path = _gltf(tmp_path, {"baseColorTexture": "base", "metallicRoughnessTexture": "mr",
                            "baseColorFactor": colour, "metallicFactor": 1.0,
                            "roughnessFactor": 0.5},
                 {"base": BASE, "mr": _metal_rough()})
    [mesh] = load_meshes(path)
    m = mesh.material
    b = srgb_decode(BASE / 255.0)
    metal = np.zeros((8, 8, 1))
    metal[:, :4] = 1.0
    assert np.allclose(m.diffuse, colour[:3]) and np.allclose(m.specular, 1.0)
    assert m.diffuse_map.colorspace == m.specular_map.colorspace == "srgb"   # 8-bit, as read
    assert m.diffuse_map.image.dtype == m.specular_map.image.dtype == np.uint8
    assert np.array_equal(m.diffuse_map.image[..., :3], _levels(b * (1 - metal)))
    assert np.array_equal(m.specular_map.image[..., :3], _levels(
        0.04 * (1 - metal) + np.array(colour[:3]) * b * metal))
    # the left half is a metal (no diffuse), the right half paint (its base texels exactly,
    # and a grey 0.04 highlight)
    assert np.all(m.diffuse_map.image[:, :4, :3] == 0)
    assert np.array_equal(m.diffuse_map.image[:, 4:, :3], BASE[:, 4:])
    assert np.all(m.specular_map.image[:, 4:, :3] == _levels(np.array(0.04)))
    # shininess from the mean roughness (0.5 x the ramp's mean 128/255)
    from glshade.io.filematerials import roughness_shininess
    ramp = np.linspace(64, 192, 8).astype(np.uint8) / 255.0
    assert m.shininess == pytest.approx(roughness_shininess(0.5 * ramp.mean()))
    gl, report = _check_gl_matches_reference(mesh)
    left, right = gl.color[8:56, 12:28], gl.color[8:56, 36:52]
    assert left.mean() != pytest.approx(right.mean(), abs=0.02)   # the halves differ


def test_a_partly_metallic_base_texture_is_exact_for_its_metallic(tmp_path):
    path = _gltf(tmp_path, {"baseColorTexture": "base", "metallicFactor": 0.5},
                 {"base": BASE})
    [mesh] = load_meshes(path)
    b = srgb_decode(BASE / 255.0)
    assert np.array_equal(mesh.material.diffuse_map.image[..., :3], _levels(0.5 * b))
    assert np.array_equal(mesh.material.specular_map.image[..., :3], _levels(0.02 + 0.5 * b))
    _check_gl_matches_reference(mesh)


def test_a_sixteen_bit_base_texture_bakes_float_maps(tmp_path):
    grey = (np.arange(64, dtype=np.uint16) * 1000).reshape(8, 8)
    out = io.BytesIO()
    Image.fromarray(grey).save(out, format="PNG")
    path = _gltf(tmp_path, {"baseColorTexture": "base", "metallicFactor": 0.5},
                 {"base": out.getvalue()})
    [mesh] = load_meshes(path)
    d = mesh.material.diffuse_map
    assert d.image.dtype == np.float32 and d.colorspace == "linear"
    assert np.allclose(d.image[..., 0], 0.5 * srgb_decode(grey / 65535.0), atol=1e-6)
    _check_gl_matches_reference(mesh)


def test_a_metallic_roughness_texture_of_another_size_is_sampled_at_the_base_texels(tmp_path):
    path = _gltf(tmp_path, {"baseColorTexture": "base", "metallicRoughnessTexture": "mr",
                            "metallicFactor": 1.0},
                 {"base": BASE, "mr": _metal_rough((2, 2), split=1)})
    [mesh] = load_meshes(path)
    diffuse = mesh.material.diffuse_map.image
    assert diffuse.shape[:2] == (8, 8)
    assert np.all(diffuse[:, :4, :3] == 0)
    assert np.array_equal(diffuse[:, 4:, :3], BASE[:, 4:])


def test_only_a_metallic_roughness_texture(tmp_path):
    path = _gltf(tmp_path, {"metallicRoughnessTexture": "mr", "baseColorFactor":
                            [0.2, 0.4, 0.6, 1], "metallicFactor": 1.0},
                 {"mr": _metal_rough()})
    [mesh] = load_meshes(path)
    m = mesh.material
    assert np.all(m.diffuse_map.image[:, 4:, :3] == 255)      # paint: kd = base factor
    assert np.array_equal(m.specular_map.image[:, :4, :3],     # metal: ks = base
                          np.broadcast_to(_levels(np.array([0.2, 0.4, 0.6])), (8, 4, 3)))
    _check_gl_matches_reference(mesh)


@pytest.mark.parametrize("metallic", [0.0, 1.0])
def test_a_material_that_needs_no_baking_keeps_the_files_srgb_texture(tmp_path, metallic):
    path = _gltf(tmp_path, {"baseColorTexture": "base", "metallicFactor": metallic},
                 {"base": BASE})
    [mesh] = load_meshes(path)
    assert mesh.material.diffuse_map.colorspace == "srgb"
    assert np.array_equal(mesh.material.diffuse_map.image[..., :3], BASE)
    assert (mesh.material.specular_map is not None) == (metallic > 0)

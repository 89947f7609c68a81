"""Texture import problems a fresh-user trial found: trimesh's unnamed glTF
materials, MTL map options and file names with spaces, and one warning line per problem
(never a false "no material map uses it", never the same line twice)."""
import io
import json

import numpy as np
import pytest
import trimesh
from PIL import Image

import glshade as gs
from glshade.io.filematerials import gltf_document
from glshade.io.filetextures import decode_texture
from glshade.io.meshfile import load_meshes
from glshade.model.texture import srgb_decode

QUAD_OBJ = ("mtllib m.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
            "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl tex\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n")
TEXELS = np.random.default_rng(3).integers(0, 256, (8, 8, 3), dtype=np.uint8)


def png_of(image: Image.Image) -> bytes:
    out = io.BytesIO()
    image.save(out, format="PNG")
    return out.getvalue()


def png_bytes(texels: np.ndarray) -> bytes:
    return png_of(Image.fromarray(texels))


def render_both(mesh, size=48):
    scene = gs.Scene(meshes=[mesh], lights=[gs.PointLight(position=(0.5, 0.5, 3.0))])
    with gs.Renderer(size) as r:
        gl = r.render(scene, "phong")
    return gl, gs.render_reference(scene, "phong", size)

QUAD = dict(vertices=[[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], faces=[[0, 1, 2], [0, 2, 3]])
QUAD_UV = [[0, 0], [1, 0], [1, 1], [0, 1]]


def trimesh_quad(material=None):
    quad = trimesh.Trimesh(**QUAD, process=False)
    if material is None:   # what a user writes: an image, no material, no name
        quad.visual = trimesh.visual.TextureVisuals(uv=QUAD_UV, image=Image.fromarray(TEXELS))
    else:
        quad.visual = trimesh.visual.TextureVisuals(uv=QUAD_UV, material=material)
    return quad


def messages(record) -> list[str]:
    return [str(w.message) for w in record]


def test_a_trimesh_glb_keeps_its_unnamed_material_and_texture(tmp_path):
    path = tmp_path / "quad.glb"
    path.write_bytes(trimesh_quad().export(file_type="glb"))
    assert "name" not in json.dumps(gltf_document(path.read_bytes(), "glb")["materials"])
    with pytest.warns(gs.MeshWarning) as record:   # trimesh leaves metallicFactor out
        [mesh] = load_meshes(path)
    assert len(record) == 1 and "no metallicFactor" in messages(record)[0]
    assert mesh.name == "quad:material 0"
    texture = mesh.material.diffuse_map
    assert texture is not None and np.array_equal(texture.image[..., :3], TEXELS)
    assert mesh.material.specular_map is texture     # a metal: the texture tints ks
    assert mesh.material.diffuse == pytest.approx((0.0, 0.0, 0.0))


def test_an_unnamed_dielectric_gltf_material_keeps_its_factor_and_draws(tmp_path):
    material = trimesh.visual.material.PBRMaterial(
        baseColorTexture=Image.fromarray(TEXELS), baseColorFactor=[128, 255, 255, 255],
        metallicFactor=0.0)
    path = tmp_path / "quad.glb"
    path.write_bytes(trimesh_quad(material).export(file_type="glb"))
    [mesh] = load_meshes(path)          # no warning: everything in it is used
    assert mesh.material.diffuse == pytest.approx((128 / 255, 1.0, 1.0), abs=1e-6)
    assert mesh.material.diffuse_map is not None and mesh.material.specular_map is None
    gl, ref = render_both(mesh)
    assert np.array_equal(gl.mask, ref.mask)
    assert np.ptp(gl.color[gl.mask][:, 1]) > 0.3     # the texture shows


def test_an_unnamed_gltf_with_an_external_image_reads_it_without_a_false_warning(tmp_path):
    path = gltf_with(tmp_path, {"index": 0}, name=None)
    doc = json.loads(path.read_text())
    assert "name" not in doc["materials"][0] and doc["images"] == [{"uri": "t.png"}]
    [mesh] = load_meshes(path)      # no warning (the suite makes one an error)
    assert mesh.name == "model:material 0"
    assert mesh.material.diffuse_map is not None
    assert np.array_equal(mesh.material.diffuse_map.image[..., :3], TEXELS)


def test_gltf_materials_are_found_by_index_even_with_shared_names(tmp_path):
    quad = trimesh.Trimesh(**QUAD, process=False)
    other = quad.copy()
    other.apply_translation((3, 0, 0))
    for mesh, colour in ((quad, [255, 0, 0, 255]), (other, [0, 0, 255, 255])):
        mesh.visual = trimesh.visual.TextureVisuals(
            uv=QUAD_UV, material=trimesh.visual.material.PBRMaterial(
                name="paint", baseColorFactor=colour, metallicFactor=0.0))
    path = tmp_path / "two.glb"
    path.write_bytes(trimesh.Scene([quad, other]).export(file_type="glb"))
    meshes = load_meshes(path)
    colours = sorted(m.material.diffuse for m in meshes)
    assert colours == [pytest.approx((0, 0, 1)), pytest.approx((1, 0, 0))]
    assert sorted(m.name for m in meshes) == ["two:paint (0)", "two:paint (1)"]


def gltf_with(tmp_path, texture_ref: dict, uri: str = "t.png", name: str | None = "m"):
    """A .gltf quad whose material (``name``; None: unnamed) has ``texture_ref`` as its
    baseColorTexture and whose one image is the file ``uri``."""
    (tmp_path / "t.png").write_bytes(png_bytes(TEXELS))
    files = trimesh_quad(trimesh.visual.material.PBRMaterial(
        name=name, baseColorTexture=Image.fromarray(TEXELS), metallicFactor=0.0)
    ).export(file_type="gltf")
    doc = json.loads(files["model.gltf"])
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = texture_ref
    doc["images"] = [{"uri": uri}]
    for file_name, data in files.items():
        if file_name != "model.gltf":
            (tmp_path / file_name).write_bytes(data)
    (tmp_path / "model.gltf").write_text(json.dumps(doc))
    return tmp_path / "model.gltf"


@pytest.mark.parametrize("ref, uri, says", [
    ({"index": 0, "texCoord": 1}, "t.png", "it uses TEXCOORD_1; glshade reads TEXCOORD_0 only"),
    ({"index": 5}, "t.png", "texture index 5: the file has 1 texture"),
    ({"index": 0}, "https://example.com/t.png", "a URL"),
    ({"index": 0}, "/abs/t.png", "an absolute path"),
])
def test_a_gltf_map_that_cannot_be_drawn_is_one_line_saying_why(tmp_path, ref, uri, says):
    path = gltf_with(tmp_path, ref, uri)
    with pytest.warns(gs.MeshWarning) as record:
        [mesh] = load_meshes(path)
    lines = messages(record)
    assert len(lines) == 1, lines
    assert "material 'm': diffuse_map" in lines[0] and says in lines[0], lines
    assert "no material map uses it" not in lines[0]
    assert mesh.material.diffuse_map is None


def obj_with(folder, mtl: str, usemtl: str = "tex", images=("t.png",)):
    (folder / "m.mtl").write_text(mtl)
    (folder / "q.obj").write_text(QUAD_OBJ.replace("usemtl tex", f"usemtl {usemtl}"))
    for name in images:
        (folder / name).write_bytes(png_bytes(TEXELS))
    return folder / "q.obj"


def loaded_with_one_warning(path):
    """(the one Mesh of ``path``, the one MeshWarning line its loading raised)."""
    with pytest.warns(gs.MeshWarning) as record:
        [mesh] = load_meshes(path)
    lines = messages(record)
    assert len(lines) == 1, lines
    return mesh, lines[0]


def test_mtl_map_options_clamp_and_one_line_for_the_ignored_ones(tmp_path):
    path = obj_with(tmp_path, "newmtl tex\nKd 1 1 1\nmap_Kd -clamp on -t 0.1 0 0 -s 2 2 3 t.png\n")
    mesh, line = loaded_with_one_warning(path)
    assert "options -t 0.1 0 0, the w of -s (3; for 3D textures) " \
        "ignored (glshade applies -clamp and the u and v of -s and -o)" in line, line
    texture = mesh.material.diffuse_map
    assert texture is not None and texture.wrap == "clamp" and texture.name == "t.png"
    # default-valued options and -clamp off say nothing
    path = obj_with(tmp_path, "newmtl tex\nKd 1 1 1\nmap_Kd -clamp off -s 1 1 1 -bm 1.0 t.png\n")
    [mesh] = load_meshes(path)
    assert mesh.material.diffuse_map.wrap == "repeat"


def test_mtl_scale_and_offset_transform_the_texture_coordinates(tmp_path, recwarn):
    """``-s u v`` and ``-o u v`` look each texel up at uv * s + o (three.js's repeat and
    offset, Blender's mapping): the same pixels as an OBJ whose vt are transformed so."""
    statement = "map_Kd -s 2 0.5 -o 0.25 0.1 0 t.png"
    [mesh] = load_meshes(obj_with(tmp_path, f"newmtl tex\nKd 1 1 1\n{statement}\n"
                                            f"map_Ks -o 0.25 0.1 -s 2 0.5 1 t.png\n"))
    assert not recwarn.list, messages(recwarn.list)
    by_corner = {tuple(p[:2]): tuple(t) for p, t in zip(mesh.positions.tolist(),
                                                        mesh.uvs.tolist(), strict=True)}
    assert by_corner == {tuple(float(x) for x in p[:2]): (u * 2 + 0.25, v * 0.5 + 0.1)
                         for p, (u, v) in zip(QUAD["vertices"], QUAD_UV, strict=True)}
    moved = tmp_path / "moved"
    moved.mkdir()
    obj = obj_with(moved, "newmtl tex\nKd 1 1 1\nmap_Kd t.png\nmap_Ks t.png\n")
    vts = "".join(f"vt {u * 2 + 0.25:.17g} {v * 0.5 + 0.1:.17g}\n" for u, v in QUAD_UV)
    text = obj.read_text()
    obj.write_text(text[:text.index("vt ")] + vts + text[text.index("usemtl"):])
    [by_hand] = load_meshes(obj)
    ours, theirs = render_both(mesh), render_both(by_hand)
    assert np.array_equal(ours[0].color, theirs[0].color)              # GL
    assert np.array_equal(ours[1].color, theirs[1].color)              # the reference
    identity, = load_meshes(obj_with(tmp_path, "newmtl tex\nKd 1 1 1\nmap_Kd t.png\n"))
    assert not np.array_equal(render_both(identity)[0].color, ours[0].color)


@pytest.mark.parametrize("option", ["-s nan 1", "-o inf", "-s 1e300 1"])
def test_a_scale_or_offset_that_is_not_a_sane_number_is_ignored_and_named(tmp_path, option):
    path = obj_with(tmp_path, f"newmtl tex\nKd 1 1 1\nmap_Kd {option} t.png\n")
    mesh, line = loaded_with_one_warning(path)
    assert f"options {option} (not numbers within ±1,000,000) ignored" in line, line
    assert sorted(map(tuple, mesh.uvs.tolist())) == sorted(map(tuple, QUAD_UV))


def test_maps_that_disagree_on_scale_and_offset_get_neither_and_say_so(tmp_path):
    path = obj_with(tmp_path, "newmtl tex\nKd 1 1 1\nmap_Kd -s 2 2 t.png\nmap_Ks t.png\n")
    mesh, line = loaded_with_one_warning(path)
    assert "its maps ask for different -s / -o (diffuse_map -s 2 2 -o 0 0, " \
        "specular_map -s 1 1 -o 0 0)" in line and "none is applied" in line, line
    assert sorted(map(tuple, mesh.uvs.tolist())) == sorted(map(tuple, QUAD_UV))


def test_an_mtl_image_name_with_a_space_is_that_file(tmp_path):
    path = obj_with(tmp_path, "newmtl tex\nKd 1 1 1\nmap_Kd my checker.png\n",
                    images=("my checker.png",))
    [mesh] = load_meshes(path)
    assert mesh.material.diffuse_map is not None
    assert mesh.material.diffuse_map.name == "my checker.png"


def test_a_missing_mtllib_warns_once(tmp_path):
    (tmp_path / "q.obj").write_text(QUAD_OBJ.replace("m.mtl", "gone.mtl"))
    with pytest.warns(gs.MeshWarning) as record:
        load_meshes(tmp_path / "q.obj")
    lines = messages(record)
    assert len(lines) == 1 and "gone.mtl" in lines[0], lines


def test_usemtl_naming_no_mtl_material_warns(tmp_path):
    path = obj_with(tmp_path, "newmtl other\nKd 1 0 0\nmap_Kd t.png\n", usemtl="tex")
    with pytest.warns(gs.MeshWarning) as record:
        [mesh] = load_meshes(path)
    lines = messages(record)
    assert len(lines) == 1, lines
    assert "usemtl 'tex': no such material in m.mtl (it defines 'other')" in lines[0]
    assert mesh.material.diffuse_map is None


def test_an_mtl_that_no_usemtl_uses_warns(tmp_path):
    path = obj_with(tmp_path, "newmtl tex\nKd 1 0 0\nmap_Kd t.png\n")
    path.write_text(QUAD_OBJ.replace("usemtl tex\n", ""))
    with pytest.warns(gs.MeshWarning) as record:
        [mesh] = load_meshes(path)
    lines = messages(record)
    assert len(lines) == 1 and "m.mtl defines 'tex' but no usemtl line uses it" in lines[0]
    assert mesh.material.diffuse_map is None


def test_an_unknown_mtl_statement_warns_with_did_you_mean(tmp_path):
    path = obj_with(tmp_path, "newmtl tex\nKd 1 1 1\nmap_Kdd t.png\n")
    with pytest.warns(gs.MeshWarning) as record:
        [mesh] = load_meshes(path)
    lines = messages(record)
    assert len(lines) == 1, lines
    assert "m.mtl:3: unknown statement 'map_Kdd' skipped; did you mean 'map_Kd'?" in lines[0]
    # statements glshade knows and does not use stay quiet
    path = obj_with(tmp_path, "newmtl tex\nKd 1 1 1\nNi 1.45\nTf 1 1 1\nmap_Ka t.png\n")
    load_meshes(path)


def test_sixteen_bit_grey_and_palette_pngs_decode_as_their_values(tmp_path):
    grey = np.linspace(0, 65535, 64, dtype=np.uint16).reshape(8, 8)
    (tmp_path / "t.png").write_bytes(png_of(Image.fromarray(grey)))
    path = obj_with(tmp_path, "newmtl tex\nKd 1 1 1\nmap_Kd t.png\n", images=())
    [mesh] = load_meshes(path)
    texture = mesh.material.diffuse_map
    assert texture.image.dtype == np.float32 and texture.colorspace == "linear"
    expected = srgb_decode(grey / 65535.0)
    assert np.allclose(texture.image[..., 0], expected, atol=1e-6)
    assert np.array_equal(texture.image[..., 0], texture.image[..., 2])
    assert texture.image.max() <= 1.0 and np.ptp(texture.image) > 0.9   # never all white
    # grey + alpha and palette images: their own RGB
    la = Image.fromarray(np.stack([TEXELS[..., 0], TEXELS[..., 1]], axis=2), mode="LA")
    assert np.array_equal(decode_texture(png_of(la), "la.png").image[..., 0],
                          TEXELS[..., 0])
    pal = Image.fromarray(TEXELS).convert("P", palette=Image.Palette.ADAPTIVE, colors=16)
    decoded = decode_texture(png_of(pal), "p.png").image
    assert np.array_equal(decoded, np.asarray(pal.convert("RGB")))


def test_load_mesh_says_when_it_leaves_the_files_materials_out(tmp_path, recwarn):
    """gs.load_mesh makes one Mesh with Material(); a file with materials of its own says so
    once, naming gs.load_meshes (top level, like load_mesh); asked for explicitly (a material
    given, file_materials=False) it says nothing."""
    path = obj_with(tmp_path, "newmtl tex\nKd 1 0 0\nmap_Kd t.png\n")
    with pytest.warns(gs.MeshWarning, match=r"q\.obj: has 1 material\(s\) of its own with "
                                            r"diffuse_map; load_mesh makes one Mesh with "
                                            r"Material\(\): use gs\.load_meshes\(path\)"):
        mesh = gs.load_mesh(path)
    assert mesh.material.diffuse_map is None
    recwarn.clear()
    gs.load_mesh(path, gs.Material(diffuse=0.5))
    gs.load_meshes(path, file_materials=False)
    [textured] = gs.load_meshes(path)
    assert not recwarn.list, messages(recwarn.list)
    assert textured.material.diffuse_map is not None


def test_a_gltf_emissive_texture_without_its_factor_says_it_emits_nothing(tmp_path):
    path = gltf_with(tmp_path, {"index": 0})
    doc = json.loads(path.read_text())
    doc["materials"][0]["emissiveTexture"] = {"index": 0}
    doc["materials"][0].pop("emissiveFactor", None)
    path.write_text(json.dumps(doc))
    with pytest.warns(gs.MeshWarning) as record:
        [mesh] = load_meshes(path)
    lines = messages(record)
    assert len(lines) == 1 and "material 'm': an emissiveTexture but emissiveFactor absent " \
        "(glTF's default is 0), so the texture emits nothing; give emissiveFactor [1, 1, 1]" \
        in lines[0], lines
    doc["materials"][0]["emissiveFactor"] = [1, 1, 1]
    path.write_text(json.dumps(doc))
    [mesh] = load_meshes(path)       # no warning: the suite makes one an error
    assert mesh.material.emissive_map is not None and tuple(mesh.material.emissive) == (1, 1, 1)

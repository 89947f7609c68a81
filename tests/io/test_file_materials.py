"""Materials in mesh files: OBJ + MTL and glTF 2.0 mapped onto glshade's Material, one mesh per
material group, overridden by a scene file's material, turned off by an option
(glshade.io.filematerials, docs/assets.md)."""
import json

import numpy as np
import pytest
import trimesh

import glshade as gs
from glshade.io.filematerials import parse_mtl, pbr_material
from glshade.io.meshfile import load_meshes
from glshade.io.studio import load_input
from glshade.model import presets
from glshade.model.errors import SceneError
from glshade.model.mesh import srgb_to_linear

# the MTL below carries two notes on purpose (a spectral Kd, an opacity); each load warns them
pytestmark = pytest.mark.filterwarnings("ignore:two.obj. two.mtl")

MTL = """# two materials
newmtl red
Ka 0.2 0 0
Kd 0.8 0.1 0.1
Ks 0.5 0.5 0.5
Ke 0 0 0.1
Ns 64
illum 2
newmtl blue
Kd 0.1 0.1 0.8
Ks 1 1 1
d 0.5
illum 1
newmtl lamp
Kd 1 1 0.5
illum 0
newmtl odd
Kd spectral curve.spd
"""
OBJ = ("mtllib two.mtl\nv -1 -1 0\nv 1 -1 0\nv -1 1 0\nv 1 1 0\n"
       "usemtl red\nf 1 2 3\nusemtl blue\nf 2 4 3\n")


def lin(*c):
    return tuple(srgb_to_linear(np.asarray(c, float)))


def test_mtl_fields_map_onto_the_phong_material_decoded_from_srgb():
    found, notes = parse_mtl(MTL, "two.mtl")
    red, blue, lamp = found["red"], found["blue"], found["lamp"]
    assert np.allclose(red.diffuse, lin(0.8, 0.1, 0.1)) and np.allclose(red.ambient, lin(0.2, 0, 0))
    assert np.allclose(red.specular, lin(0.5, 0.5, 0.5)) and red.shininess == 64
    assert np.allclose(red.emissive, lin(0, 0, 0.1))
    assert np.allclose(blue.specular, 0) and np.allclose(blue.diffuse, lin(0.1, 0.1, 0.8))
    assert np.allclose(lamp.emissive, lin(1, 1, 0.5)) and np.allclose(lamp.diffuse, 0)
    assert np.allclose(lamp.ambient, 0) and np.allclose(lamp.specular, 0)
    assert notes == ["two.mtl:18: Kd 'spectral curve.spd' skipped (spectral colours are not "
                     "read; give RGB)",
                     "two.mtl: material 'blue': opacity d 0.5 ignored (glshade draws opaque "
                     "surfaces)"], notes


@pytest.fixture()
def two(tmp_path):
    (tmp_path / "two.mtl").write_text(MTL)
    (tmp_path / "two.obj").write_text(OBJ)
    return tmp_path / "two.obj"


def test_material_groups_become_meshes_and_render_in_their_colours(two, renderer):
    with pytest.warns(gs.MeshWarning, match="two.mtl:18: Kd 'spectral curve.spd' skipped"):
        meshes = load_meshes(two)
    assert sorted(m.name for m in meshes) == ["two:blue", "two:red"]
    scene = load_input(two).scene
    gl = renderer.render(scene, "phong")
    gs.assert_close(gl, gs.render_reference(scene, "phong", renderer.size))
    covered = gl.color[gl.mask]
    assert (covered[:, 0] > 3 * covered[:, 2]).sum() > 500     # the red half
    assert (covered[:, 2] > 3 * covered[:, 0]).sum() > 500     # the blue half


def test_an_option_and_a_preset_turn_file_materials_off(two):
    assert len(load_input(two, file_materials=False).scene.meshes) == 1
    assert len(load_input(two, preset="metal").scene.meshes) == 1
    assert len(load_meshes(two, file_materials=False)) == 1


def test_a_scene_file_overrides_the_file_material_or_turns_it_off(two):
    folder = two.parent
    (folder / "a.toml").write_text('[[meshes]]\nfile = "two.obj"\n')
    (folder / "b.toml").write_text('[[meshes]]\nfile = "two.obj"\nmaterial = "gold"\n')
    (folder / "c.toml").write_text('[[meshes]]\nfile = "two.obj"\nfile_materials = false\n')
    assert len(gs.load_scene(folder / "a.toml").scene.meshes) == 2
    gold = gs.load_scene(folder / "b.toml").scene.meshes
    assert len(gold) == 1 and gold[0].material.diffuse[2] < gold[0].material.diffuse[0]
    assert gs.load_scene(folder / "c.toml").scene.meshes[0].material == gs.Material()
    with pytest.raises(SceneError, match="--no-file-materials apply to a mesh file"):
        load_input(folder / "a.toml", file_materials=False)


def test_gltf_metallic_roughness_maps_onto_phong(tmp_path):
    tm = trimesh.creation.icosphere(2)
    files = trimesh.exchange.gltf.export_gltf(trimesh.Scene(tm), embed_buffers=True)
    doc = json.loads(files["model.gltf"])
    doc["materials"] = [{"name": "paint", "emissiveFactor": [0, 0, 0.2],
                         "pbrMetallicRoughness": {"baseColorFactor": [1, 0.5, 0, 1],
                                                  "metallicFactor": 0.25,
                                                  "roughnessFactor": 0.5}}]
    doc["meshes"][0]["primitives"][0]["material"] = 0
    (tmp_path / "ball.gltf").write_text(json.dumps(doc))
    [mesh] = load_meshes(tmp_path / "ball.gltf")
    m = mesh.material
    assert mesh.name == "ball:paint"
    assert np.allclose(m.diffuse, [0.75, 0.375, 0])            # base (1 - metallic), linear
    assert np.allclose(m.specular, [0.28, 0.155, 0.03])        # 0.04 (1 - m) + base m
    assert m.shininess == pytest.approx(2 / 0.25 ** 2 - 2)     # alpha = roughness^2
    assert np.allclose(m.emissive, [0, 0, 0.2])
    assert pbr_material({}).shininess == 0.0                   # glTF defaults: rough metal


def test_the_batch_mesh_cache_keeps_file_materials_or_dresses_one_mesh(two):
    from glshade.batch.meshcache import MeshCache
    from glshade.io.schema import Table

    cache = MeshCache()
    groups, _ = cache.build(Table({"file": "two.obj"}, "meshes[0]"), two.parent)
    assert sorted(m.name for m in groups) == ["two:blue", "two:red"]
    gold, _ = cache.build(Table({"file": "two.obj", "material": "gold"}, "meshes[0]"),
                          two.parent)
    assert isinstance(gold, gs.Mesh) and gold.material == presets.preset("gold")


def test_a_double_sided_gltf_material_lights_both_sides(tmp_path):
    tm = trimesh.creation.box()
    files = trimesh.exchange.gltf.export_gltf(trimesh.Scene(tm), embed_buffers=True)
    doc = json.loads(files["model.gltf"])
    doc["materials"] = [{"name": "cloth", "doubleSided": True}, {"name": "card"}]
    doc["meshes"][0]["primitives"][0]["material"] = 0
    (tmp_path / "a.gltf").write_text(json.dumps(doc))
    doc["meshes"][0]["primitives"][0]["material"] = 1
    (tmp_path / "b.gltf").write_text(json.dumps(doc))
    assert [m.two_sided for m in load_meshes(tmp_path / "a.gltf")] == [True]
    assert [m.two_sided for m in load_meshes(tmp_path / "b.gltf")] == [False]
    (tmp_path / "s.toml").write_text('[[meshes]]\nfile = "a.gltf"\n')
    assert gs.load_scene(tmp_path / "s.toml").scene.meshes[0].two_sided
    studio = load_input(tmp_path / "a.gltf").scene.meshes[0]    # creased, still two-sided
    assert studio.two_sided and studio.normals_source.startswith("area-weighted, crease")

"""Materials with a tabulated BRDF (Material(brdf=...)): GL against the float64 reference to
the accuracy targets (docs/design.md) under flat, Gouraud and Phong shading, for a table sampled
from Cook-Torrance, one read back from a MERL file glshade wrote, and one baked from a simulated
SH matrix; the variant key, light culling and the GL texture cache; negative controls."""
import dataclasses

import helpers
import numpy as np
import pytest
from helpers import float_error_ratio

import glshade as gs
from glshade.brdf import gonio, micro, models, read_merl, write_merl
from glshade.brdf.merl import tabulate
from glshade.brdf.tables import table_from_function
from glshade.gl.brdf_texture import BrdfTextures
from glshade.plan.culling import lights_for


def ct(wi, wo):
    return models.cook_torrance(wi, wo, kd=0.35, ks=0.65, m=0.25)


@pytest.fixture(scope="module")
def tables(tmp_path_factory):
    path = tmp_path_factory.mktemp("merl") / "ct.binary"
    write_merl(path, tabulate(lambda wi, wo: models.blinn_phong(wi, wo, kd=0.5, ks=0.4, ns=20)))
    sim = gonio.simulate(micro.VGrooves(0.4, bounces="multi"), L=6, rays=40_000, seed=1)
    return {"ct": table_from_function(ct, name="ct"), "merl": read_merl(path),
            "simulated": sim}


def with_brdf(scene, brdf, **material):
    m = scene.meshes[0]
    mat = dataclasses.replace(m.material, brdf=brdf, **material)
    return scene.replace(meshes=[dataclasses.replace(m, material=mat)])


@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
@pytest.mark.parametrize("source, mesh, lights", [
    ("ct", "ico3", "point"), ("ct", "torus", "mixed16"), ("merl", "ico3", "spot"),
    ("merl", "cube", "directional"), ("simulated", "torus", "point")])
def test_gl_matches_reference(renderer, tables, source, mesh, lights, shading):
    scene = with_brdf(helpers.scene(mesh, lights), tables[source])
    gl = renderer.render(scene, shading)
    ref = gs.render_reference(scene, shading, renderer.size)
    assert gl.keys == ref.keys and gl.keys[0].brdf_table and not gl.keys[0].specular
    report = gs.assert_close(gl, ref)           # the accuracy targets (docs/design.md)
    assert report.interior.pixels > 1000 and gl.mask.sum() > 2000
    assert float_error_ratio(gl, ref) <= 1.0
    lit = ref.color[ref.mask] - np.asarray(scene.ambient) * np.asarray(
        scene.meshes[0].material.ambient) - np.asarray(scene.meshes[0].material.emissive)
    assert lit.max() > 0.05                     # the BRDF term is really there


def test_a_different_table_fails(renderer, tables):
    scene = with_brdf(helpers.scene("ico3", "point"), tables["ct"])
    gl = renderer.render(scene, "phong")
    brighter = gs.BrdfTable(tables["ct"].values * 1.03)
    ref = gs.render_reference(with_brdf(scene, brighter), "phong", renderer.size)
    with pytest.raises(AssertionError):
        gs.assert_close(gl, ref)


def test_gouraud_and_phong_differ_for_a_sharp_table(renderer):
    """The contrast the project is about survives: on a coarse mesh a sharp tabulated lobe is
    lit per fragment by Phong and smeared (or missed) by Gouraud."""
    sharp = table_from_function(lambda wi, wo: models.cook_torrance(wi, wo, kd=0.2, ks=0.8,
                                                                    m=0.08), (90, 30, 60))
    scene = with_brdf(helpers.scene("ico1", "directional"), sharp)
    g, p = (gs.render_reference(scene, s, (128, 128)) for s in ("gouraud", "phong"))
    both = g.mask & p.mask
    assert np.abs(g.color - p.color)[both].max() > 0.2


def test_key_culling_and_auto_shading(tables):
    table = tables["ct"]
    scene = with_brdf(helpers.scene("ico3", "point"), table, diffuse=0.0, specular=0.0)
    mesh = scene.meshes[0]
    key = gs.variant_key(scene, mesh, "phong")
    assert key.brdf_table and not key.specular and "#define BRDF_TABLE 1" in key.prelude()
    plain_scene = helpers.scene("ico3", "point")
    assert not gs.variant_key(plain_scene, plain_scene.meshes[0], "phong").brdf_table
    # kd = ks = 0: only the table can light the mesh, so a dim light must be kept for it ...
    dim = [gs.PointLight(position=(1.5, 2.0, 3.0), intensity=0.004, attenuation=(1, 0, 0))]
    assert lights_for(scene.replace(lights=dim), mesh) == tuple(dim)
    # ... and the same light is dropped for the plain material with kd = ks = 0
    plain = with_brdf(scene.replace(lights=dim), None)
    assert lights_for(plain, plain.meshes[0]) == ()
    frame = gs.render_reference(scene, "auto", (64, 64))
    assert frame.keys[0].shading == "phong" and "tabulated BRDF" in frame.choices[0]


def test_texture_uploaded_once_and_released(make_renderer, tables):
    r = make_renderer((64, 64))
    scene = with_brdf(helpers.scene("ico3", "point"), tables["ct"])
    r.render(scene, "phong")
    before = r.gl_objects()
    r.render(scene.replace(background=(0.2, 0.2, 0.2)), "gouraud")
    # gouraud adds a program and a vertex array, not a second texture
    assert r.gl_objects() == before + 2
    with r.ctx as ctx:
        textures = BrdfTextures(ctx)
        table = gs.BrdfTable(np.ones((4, 5, 6)))
        assert textures.get(table) is textures.get(table)
        assert textures.get(tables["ct"]) is not textures.get(table)
        assert textures.object_count == 2
        del table                                   # a table that is gone is freed
        textures.get(tables["ct"])
        assert textures.object_count == 1
        textures.release()
    r.close()
    assert r.gl_objects() == 0


def test_simulated_and_measured_convert_in_material(tables):
    m = gs.Material(brdf=tables["simulated"])
    assert isinstance(m.brdf, gs.BrdfTable) and m.brdf.shape == gonio.GONIO_TABLE_SHAPE
    assert gs.Material(brdf=tables["simulated"]).brdf is m.brdf      # baked once
    merl = gs.Material(brdf=tables["merl"]).brdf
    assert merl.shape == (90, 90, 180)
    # bin for bin: the value at a bin with data is the MERL value (float32)
    raw = tables["merl"]
    i, j, k = 40, 20, 33
    assert raw.valid[i, j, k]
    np.testing.assert_allclose(merl.values[i, j, k], raw.values[:, i, j, k], rtol=1e-6)

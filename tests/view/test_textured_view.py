"""`glshade view` draws texture maps as the GL backend does: the page embeds each textured
mesh's uvs (and UV tangents for a normal map) and each map's texels with glshade's own mip
levels, uploads them with glshade.gl.map_textures' formats and sampler state on its units, and
runs the textured variants' GLSL; its panels match glshade's GL render within the accuracy
target.  Maps over the page's texture budget are left out with one RenderWarning."""
import base64
import warnings
from dataclasses import replace

import numpy as np
import pytest
import view_helpers as vh
from texture_scenes import normal_mapped_quad, texels

import glshade as gs
from glshade.gl.map_textures import MAP_UNITS
from glshade.view import data as view_data
from glshade.view import page as view_page


def diffuse_plane(filter: str = "trilinear") -> gs.Scene:
    """gs.plane (its own uvs, repeated twice across) with a random-texel sRGB diffuse map,
    seen obliquely so the far side is minified (the mip levels show)."""
    p0 = gs.plane(2.0, 4)
    mesh = gs.Mesh(p0.positions, p0.faces, normals=p0.normals, uvs=p0.uvs * 2.0,
                   material=gs.Material(diffuse=0.8, specular=0.3, shininess=30,
                                        diffuse_map=gs.Texture(texels(3), filter=filter)),
                   name="diffuse plane")
    return gs.Scene(meshes=[mesh], lights=[gs.PointLight(position=(1.0, 1.5, 2.5))],
                    camera=gs.Camera(eye=(0.3, -2.2, 1.6), target=(0, 0, 0), up=(0, 0, 1)))


def page_of(browser, scene, tmp_path):
    html = view_page.export_html(scene, tmp_path / "v.html", vh.SIZE)
    return vh.Page(browser, html.as_uri(), offline=True)


def check_matches_gl(browser, scene, tmp_path, shadings):
    with warnings.catch_warnings():
        warnings.simplefilter("error", gs.RenderWarning)   # no "untextured" warning any more
        pg = page_of(browser, scene, tmp_path)
    try:
        if "flat" in shadings:
            pg.js("glshadeView.set({flat: true})")
        with gs.Renderer(size=vh.SIZE) as r:
            reps, ref = vh.compare_panels(pg, scene, r, shadings)
            untextured = r.render(ref.replace(meshes=[
                m.with_material(gs.Material(diffuse=m.material.diffuse,
                                            specular=m.material.specular,
                                            shininess=m.material.shininess))
                for m in ref.meshes]), shadings[-1])
        assert all(m.material.maps for m in ref.meshes)
        print("\n" + "; ".join(f"{sh}: {vh.describe(x)}" for sh, x in reps.items()))
        assert not pg.errors() and pg.blocked == [], (pg.console, pg.blocked)
        for sh, rep in reps.items():
            assert not rep.failures(vh.TOLERANCE), f"{sh}:\n{rep}"
            assert rep.interior.pixels > 2000, "nothing in view"
        # the maps show: the same scene without them differs by far more than the tolerance
        diff = gs.diff(pg.panel(shadings[-1]), untextured)
        assert diff.interior.max > 20, f"the page drew no texture:\n{diff}"
    finally:
        pg.close()


@pytest.mark.parametrize("filter", ["trilinear", "nearest"])
def test_a_diffuse_mapped_plane_matches_gl_in_gouraud_and_phong(browser, tmp_path, filter):
    """(and in the flat panel: corner uvs, as gl.upload's flat buffers)"""
    check_matches_gl(browser, diffuse_plane(filter), tmp_path, ("flat", "gouraud", "phong"))


def test_a_float_map_matches_gl(browser, tmp_path):
    """An RGBA32F map, filtered bilinearly (OES_texture_float_linear, which llvmpipe has)."""
    sc = diffuse_plane("bilinear")
    tex = gs.Texture(texels(5).astype(np.float32) / 255, colorspace="linear")
    mesh = sc.meshes[0]
    sc = sc.replace(meshes=[mesh.with_material(replace(mesh.material, diffuse_map=tex))])
    check_matches_gl(browser, sc, tmp_path, ("phong",))


def test_a_normal_mapped_plane_matches_gl_in_phong(browser, tmp_path):
    check_matches_gl(browser, normal_mapped_quad(), tmp_path, ("phong",))


def test_the_page_embeds_uvs_tangents_and_glshades_mip_levels():
    scene = diffuse_plane()
    normal = normal_mapped_quad()
    both = scene.replace(meshes=[*scene.meshes, *normal.meshes])
    data = view_data.page_data(both, (64, 64))
    assert data["map_units"] == MAP_UNITS
    diffuse_mesh, normal_mesh = both.meshes
    d_entry, n_entry = data["meshes"]
    assert d_entry["icosphere"] is None and set(d_entry["maps"]) == {"diffuse_map"}
    assert set(n_entry["maps"]) == {"normal_map"}
    d_geo, n_geo = data["geometries"][d_entry["geometry"]], data["geometries"][n_entry["geometry"]]
    uvs = np.frombuffer(base64.b64decode(d_geo["uvs"]), "<f4").reshape(-1, 2)
    np.testing.assert_array_equal(uvs, diffuse_mesh.uvs.astype(np.float32))
    assert d_geo["uv_tangents"] is None and n_geo["uv_tangents"] is not None
    tex = diffuse_mesh.material.diffuse_map
    entry = data["textures"][d_entry["maps"]["diffuse_map"]]
    assert (entry["format"], entry["wrap"], entry["filter"]) == ("SRGB8_ALPHA8", "repeat",
                                                                   "trilinear")
    assert len(entry["levels"]) == len(tex.levels()) == 6     # 32x32 down to 1x1
    for lv, ours in zip(entry["levels"], tex.levels(), strict=True):
        got = np.frombuffer(base64.b64decode(lv["texels"]), np.uint8)
        assert (lv["width"], lv["height"]) == ours.shape[1::-1]
        np.testing.assert_array_equal(got.reshape(ours.shape), ours[::-1])   # bottom-up rows
    n_tex = data["textures"][n_entry["maps"]["normal_map"]]
    assert n_tex["format"] == "RGBA8" and len(n_tex["levels"]) == 1    # linear, bilinear
    preludes = [s["prelude"] for s in data["shaders"].values()]
    assert any("#define DIFFUSE_MAP 1" in p for p in preludes)
    assert any("#define NORMAL_MAP 1" in p for p in preludes)


def test_a_float_map_is_rgba32f():
    scene = diffuse_plane()
    mesh = scene.meshes[0]
    tex = gs.Texture(texels(1).astype(np.float32) / 255, colorspace="linear")
    data = view_data.page_data(scene.replace(meshes=[mesh.with_material(
        replace(mesh.material, diffuse_map=tex))]), (64, 64))
    (entry,) = data["textures"].values()
    assert entry["format"] == "RGBA32F"
    got = np.frombuffer(base64.b64decode(entry["levels"][0]["texels"]), "<f4")
    np.testing.assert_array_equal(got.reshape(32, 32, 4), tex.levels()[0][::-1])


def test_maps_over_the_texture_budget_are_left_out_with_one_warning(monkeypatch):
    scene = diffuse_plane()
    need = view_data.texture_bytes(scene)
    assert need == sum(lv.nbytes for lv in scene.meshes[0].material.diffuse_map.levels())
    monkeypatch.setattr(view_data, "TEXTURE_BUDGET", need - 1)
    with pytest.warns(gs.RenderWarning, match="over the page's texture budget.*"
                                              "'diffuse plane' shown untextured"):
        data = view_data.page_data(scene, (64, 64))
    assert data["textures"] == {} and data["meshes"][0]["maps"] == {}
    preludes = [s["prelude"] for s in data["shaders"].values()]
    assert preludes and all("#define DIFFUSE_MAP 0" in p for p in preludes)
    monkeypatch.setattr(view_data, "TEXTURE_BUDGET", need)
    with warnings.catch_warnings():
        warnings.simplefilter("error", gs.RenderWarning)
        assert len(view_data.page_data(scene, (64, 64))["textures"]) == 1

"""Anisotropic BRDFs (Material(brdf=AnisotropicBrdfTable)) measured against per-vertex tangents
(Mesh.tangents, Mesh.with_tangents): GL against the float64 reference to the accuracy targets
under flat, Gouraud and Phong; turning the tangents turns the highlight (exactly, on a
rotation-symmetric set-up); an isotropic BRDF through the anisotropic path equals the
isotropic path; bad tangents are SceneErrors naming the field."""
import dataclasses

import helpers
import numpy as np
import pytest
from helpers import float_error_ratio

import glshade as gs
from glshade.brdf import gonio, micro, models
from glshade.brdf.tables import aniso_table_from_function, table_from_function
from glshade.model.brdf_aniso import AnisotropicBrdfTable


@pytest.fixture(scope="module")
def brushed():
    """Brushed metal (grooves along the tangent), simulated at L = 8, as an anisotropic table."""
    res = gonio.simulate(micro.BrushedMetal(depth=0.3), L=8, rays=40_000, seed=2)
    return res.anisotropic_table()


def ring_tangents(mesh):
    """(N, 3) tangents along the big circles of a torus about z: (-y, x, 0)."""
    p = mesh.positions
    return np.stack([-p[:, 1], p[:, 0], np.zeros(len(p))], axis=1)


def with_aniso(scene, table, tangents=None, axis=None, model_matrix=None):
    m = scene.meshes[0]
    m = dataclasses.replace(m, material=dataclasses.replace(m.material, brdf=table),
                            tangents=tangents if tangents is not None else None,
                            model_matrix=m.model_matrix if model_matrix is None else model_matrix)
    if axis is not None:
        m = m.with_tangents(axis)
    return scene.replace(meshes=[m])


@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
@pytest.mark.parametrize("mesh, lights, tangents", [
    ("ico3", "point", (0.05, 1.0, 0.02)), ("torus", "mixed16", "ring"),
    ("ico3", "spot", (1.0, 0.03, 0.02))])
def test_gl_matches_reference(renderer, brushed, mesh, lights, tangents, shading):
    scene = helpers.scene(mesh, lights)
    if tangents == "ring":
        scene = with_aniso(scene, brushed, tangents=ring_tangents(scene.meshes[0]))
    else:
        scene = with_aniso(scene, brushed, axis=tangents)
    gl = renderer.render(scene, shading)
    ref = gs.render_reference(scene, shading, renderer.size)
    assert gl.keys == ref.keys and gl.keys[0].brdf_aniso and gl.keys[0].brdf_table
    report = gs.assert_close(gl, ref)           # the accuracy targets (docs/design.md)
    assert report.interior.pixels > 1000 and report.coverage_mismatches == 0
    assert float_error_ratio(gl, ref) <= 1.0
    assert ref.color[ref.mask].max() > 0.2       # the BRDF term is really there


def test_tangents_move_with_the_model_matrix(renderer, brushed):
    """A rotated, scaled mesh: GL (mat3(u_model_rel) * tangent) and the reference agree, and
    the image is not the unrotated one's."""
    rot = helpers.rotation((0.3, 1.0, 0.2), 0.7)
    rot[:3, :3] *= 1.3
    base = helpers.scene("torus", "point")
    scene = with_aniso(base, brushed, tangents=ring_tangents(base.meshes[0]), model_matrix=rot)
    for shading in ("gouraud", "phong"):
        gl = renderer.render(scene, shading)
        gs.assert_close(gl, gs.render_reference(scene, shading, renderer.size))


def flat_scene(table, angle, turn=0.0, divisions=24):
    """A plane facing the camera, camera and point light on its axis (rotation-symmetric
    about z), object-space tangents at ``angle`` (radians) from x; ``turn``: the mesh turned
    by that angle about z (model matrix; the tangents turn with it)."""
    plane = gs.plane(size=2.0, divisions=divisions)
    t = np.tile([np.cos(angle), np.sin(angle), 0.0], (len(plane.positions), 1))
    plane = dataclasses.replace(plane, material=gs.Material(ambient=0.0, brdf=table),
                                tangents=t, model_matrix=helpers.rotation((0, 0, 1), turn))
    return gs.Scene(meshes=[plane], lights=[gs.PointLight(position=(0.0, 0.0, 1.2),
                                                          intensity=0.9)],
                    camera=gs.Camera(eye=(0, 0, 2.6), target=(0, 0, 0), fov_y=50),
                    background=(0, 0, 0))


@pytest.mark.parametrize("shading", ["gouraud", "phong"])
def test_rotated_tangent_rotates_the_highlight(renderer, brushed, shading):
    """On a set-up symmetric under a quarter turn about the view axis: the mesh turned by
    90 degrees (tangents turning with it) gives the first image turned by 90 degrees, within
    1 level; tangents along y instead of x change the image (the anisotropy is rendered, not
    averaged away) -- for Phong, whose lighting does not depend on the triangulation, into
    exactly that turned image.  Every image matches the reference."""
    size = renderer.size
    scenes = [flat_scene(brushed, 0.0), flat_scene(brushed, 0.0, turn=np.pi / 2),
              flat_scene(brushed, np.pi / 2)]
    imgs = [renderer.render(s, shading) for s in scenes]
    for scene, img in zip(scenes, imgs, strict=True):
        gs.assert_close(img, gs.render_reference(scene, shading, size))
    q = [img.to_uint8().astype(int) for img in imgs]
    turned = np.rot90(q[0], k=1, axes=(0, 1))
    both = np.rot90(imgs[0].mask, 1) & imgs[1].mask
    assert np.abs(turned - q[1])[both].max() <= 1
    assert np.abs(q[0] - q[2])[imgs[0].mask & imgs[2].mask].max() > 20
    if shading == "phong":
        assert np.abs(turned - q[2])[both].max() <= 1


@pytest.mark.parametrize("brdf, levels, mean", [
    (lambda wi, wo: models.lambert(wi, wo, kd=0.6), 0, 0.0),
    (lambda wi, wo: models.cook_torrance(wi, wo, kd=0.3, ks=0.5, m=0.35), 1, 0.05)],
    ids=["lambert", "cook-torrance"])
def test_isotropic_brdf_through_the_anisotropic_path(renderer, brdf, levels, mean):
    """An isotropic BRDF baked into both table kinds renders the same image whatever the
    tangents: exactly for a constant f, within 1 level (the two tables' discretisation) for
    Cook-Torrance m = 0.35; and turning the tangent field changes the image by <= 1 level."""
    iso = table_from_function(brdf, (90, 90, 180), name="iso")
    aniso = aniso_table_from_function(brdf, 32, name="aniso")
    base = helpers.scene("ico3", "point")
    m = base.meshes[0]
    for shading in ("gouraud", "phong"):
        ref_iso = renderer.render(base.replace(meshes=[dataclasses.replace(
            m, material=dataclasses.replace(m.material, brdf=iso))]), shading)
        imgs = [renderer.render(with_aniso(base, aniso, axis=ax), shading)
                for ax in ((0.05, 1.0, 0.02), (1.0, 0.03, 0.02))]
        q0 = ref_iso.to_uint8().astype(int)
        for img in imgs:
            assert np.array_equal(img.mask, ref_iso.mask)
            d = np.abs(img.to_uint8().astype(int) - q0)[ref_iso.mask]
            assert d.max() <= levels and d.mean() <= mean
        turned = np.abs(imgs[0].to_uint8().astype(int) - imgs[1].to_uint8().astype(int))
        assert turned[ref_iso.mask].max() <= 1


def test_anisotropic_material_needs_tangents(brushed):
    m = dataclasses.replace(gs.icosphere(2), material=gs.Material(brdf=brushed))
    with pytest.raises(gs.SceneError, match=r"meshes\[0\]\.tangents"):
        gs.Scene(meshes=[m])


@pytest.mark.parametrize("make, words", [
    (lambda m: np.zeros((len(m.positions), 3)), "zero tangent"),
    (lambda m: m.normals * 2.0, "parallel to their vertex normal"),
    (lambda m: np.full((len(m.positions), 3), np.nan), "NaN"),
    (lambda m: np.ones((len(m.positions), 2)), "expected shape"),
    (lambda m: np.ones((3, 3)), "expected shape"),
    (lambda m: "x", "tangents"),
])
def test_bad_tangents_name_the_field(make, words):
    m = gs.icosphere(2)
    with pytest.raises(gs.SceneError, match="tangents") as info:
        dataclasses.replace(m, tangents=make(m))
    assert words in str(info.value)


def test_with_tangents_keeps_the_geometry():
    m = gs.icosphere(2)
    t = m.with_tangents((0.05, 1.0, 0.02))
    assert np.array_equal(t.positions, m.positions) and np.array_equal(t.normals, m.normals)
    assert t.normals_source == m.normals_source and "tangents" in repr(t)
    assert np.allclose(np.sum(t.tangents * t.normals, 1), 0, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(t.tangents, axis=1), 1.0)


def test_axis_parallel_to_a_normal_is_an_error():
    with pytest.raises(gs.SceneError, match=r"axis: \(1, 0, 0\) is parallel"):
        gs.icosphere(2).with_tangents((1.0, 0.0, 0.0))      # (1, 0, 0) is a vertex
    t = gs.plane(divisions=2).with_tangents((1.0, 0.0, 0.5)).tangents
    np.testing.assert_allclose(t, np.tile([1.0, 0.0, 0.0], (len(t), 1)))


def test_anisotropic_table_validation():
    with pytest.raises(gs.SceneError, match="brdf.values: expected shape"):
        AnisotropicBrdfTable(np.ones((4, 6, 4, 6)))
    with pytest.raises(gs.SceneError, match="2..45 nodes"):
        AnisotropicBrdfTable(np.broadcast_to(np.float32(1), (46, 46, 46, 46)))  # > 2048 layers
    with pytest.raises(gs.SceneError, match=">= 0"):
        AnisotropicBrdfTable(-np.ones((4, 4, 4, 4)))
    with pytest.raises(gs.SceneError, match="NaN"):
        AnisotropicBrdfTable(np.full((3, 3, 3, 3), np.nan))

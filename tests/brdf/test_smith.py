"""Cook-Torrance with Smith masking (Material(masking="smith")): glshade's twin against the
closed form of glshade.brdf.analytic, and against the virtual gonioreflectometer's Beckmann
microsurface (single bounce, uncorrelated masking: exactly D G1 G1 / (4 cos cos), F = 1).

Agreement as in test_gonio: z = (C_sim - C_exact) / se per SH coefficient, max |z| < 5 and
mean z^2 < 2.  The default V-cavity G must fail the same check (negative control)."""
import numpy as np
import pytest

import glshade as gs
from glshade import lighting
from glshade.brdf import analytic as A
from glshade.brdf import gonio as G
from glshade.brdf import micro

L = 6
RAYS = 200_000
M = 0.6
IOR = 1.5
Z = np.array([0.0, 0.0, 1.0])


def agrees(res, exact):
    z = (res.C - exact) / np.where(res.se > 1e-13, res.se, np.inf)
    return float(np.max(np.abs(z))) < 5.0 and float(np.mean(z * z)) < 2.0


def test_smith_g1_matches_the_closed_form():
    c = np.concatenate([np.linspace(0, 1, 20001), [1e-7, 1e-4, 1 - 1e-12]])
    for m in (0.05, 0.3, 1.0, 2.5):
        np.testing.assert_allclose(lighting.smith_g1(c, m), A.smith_G1(c, m), atol=3e-7, rtol=0)
    assert lighting.smith_g1(0.0, 0.3) == 0.0 and lighting.smith_g1(1.0, 0.3) == 1.0
    assert lighting.smith_g1(-0.5, 0.3) == 0.0


def glshade_f(masking):
    """f = S / (F pi cos_i) of glshade's Cook-Torrance term, F divided out (a mirror surface
    has F = 1; glshade's term always carries a dielectric's F)."""
    def f(wi, wo):
        s = lighting.cook_torrance(Z, wi, wo, M, IOR, "exact", masking)
        h = lighting.safe_normalize(wi + wo)
        F = lighting.fresnel_reflectance(np.sum(wi * h, -1), IOR)
        return np.where((wi[..., 2] > 0) & (wo[..., 2] > 0), s / (F * np.pi * wi[..., 2]), 0.0)
    return f


def test_cook_torrance_smith_equals_the_microfacet_closed_form():
    rng = np.random.default_rng(3)
    wi, wo = rng.normal(size=(2, 20000, 3))
    wi, wo = (np.abs(w / np.linalg.norm(w, axis=1, keepdims=True)) for w in (wi, wo))
    ok = wo[:, 2] > 1e-3                          # the renderer clamps N.V at 1e-4
    np.testing.assert_allclose(glshade_f("smith")(wi, wo)[ok],
                               A.microfacet(wi, wo, M, "smith")[ok], rtol=2e-6, atol=1e-12)
    np.testing.assert_allclose(glshade_f("v-cavity")(wi, wo)[ok],
                               A.microfacet(wi, wo, M, "v-cavity")[ok], rtol=1e-9, atol=1e-12)


@pytest.fixture(scope="module")
def beckmann_single():
    geo = micro.BeckmannMicrosurface(M, bounces="single", masking="uncorrelated")
    return G.simulate(geo, L=L, rays=RAYS, seed=31)


def test_simulated_beckmann_surface_matches_glshade_smith(beckmann_single):
    smith = G.project_isotropic(glshade_f("smith"), L, 48, 96)
    assert agrees(beckmann_single, smith)
    vcavity = G.project_isotropic(glshade_f("v-cavity"), L, 48, 96)
    assert not agrees(beckmann_single, vcavity)


def test_key_and_material():
    m = gs.Material(masking="smith")
    with pytest.raises(gs.SceneError, match="^masking: "):
        gs.Material(masking="smyth")
    mesh = gs.icosphere(2, material=m)
    light = [gs.DirectionalLight(direction=(0, 0, -1))]
    ct = gs.Scene(meshes=[mesh], lights=light, specular_model="cook-torrance")
    key = gs.variant_key(ct, mesh, "phong")
    assert key.masking == "smith" and "#define MASKING_SMITH 1" in key.prelude()
    assert gs.variant_key(ct.replace(specular_model="blinn"), mesh, "phong").masking == ""
    assert gs.Material().masking == "v-cavity"


@pytest.mark.parametrize("shading", ["gouraud", "phong"])
def test_gl_matches_reference_with_smith(renderer, shading):
    import dataclasses

    import helpers

    # light from the side, rough surface: where Smith and the V-cavity G differ most
    scene = helpers.scene("ico3", "point", model="cook-torrance").replace(
        lights=[gs.DirectionalLight(direction=(-1.0, -0.2, -0.25), intensity=1.5)])
    mesh = scene.meshes[0]
    mat = dataclasses.replace(mesh.material, masking="smith", roughness=0.6, specular=0.9)
    scene = scene.replace(meshes=[dataclasses.replace(mesh, material=mat)])
    gl, ref = renderer.render(scene, shading), gs.render_reference(scene, shading,
                                                                    renderer.size)
    gs.assert_close(gl, ref)
    v = gs.render_reference(scene.replace(meshes=[dataclasses.replace(
        mesh, material=dataclasses.replace(mat, masking="v-cavity"))]), shading, renderer.size)
    assert np.abs(v.color - ref.color).max() > 2 / 255     # the option changes the picture


def test_explicit_brdf_with_smith_is_the_renderer_term():
    """glshade.brdf.cook_torrance(masking="smith"), the explicit BRDF the reciprocity and
    albedo tables use, is pi f cos = the renderer's term (exact erfc vs A&S: ~1e-7)."""
    from glshade.brdf import models
    rng = np.random.default_rng(4)
    N, L, V = (v / np.linalg.norm(v, axis=1, keepdims=True) for v in rng.normal(size=(3, 5000, 3)))
    ok = (np.sum(N * V, 1) > 1e-3) & (np.sum(N * L, 1) > 0)
    term = models.shading_term("cook-torrance", L, V, normal=N, kd=0.0, ks=1.0, m=0.4,
                               masking="smith")
    ours = lighting.cook_torrance(N, L, V, 0.4, 1.5, "exact", "smith")
    np.testing.assert_allclose(term[ok], ours[ok], rtol=2e-6, atol=1e-9)
    with pytest.raises(ValueError, match="masking"):
        models.cook_torrance(L, V, masking="smyth")

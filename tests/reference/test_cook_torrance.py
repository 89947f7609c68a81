"""specular_model="cook-torrance": the renderer's term against glshade.brdf, the culling bound,
the variant key and its skips, and GL against the float64 reference to the accuracy targets
(3 shadings x 4 light sets x roughness 0.1 / 0.3 / 0.6 on the core meshes).

Float tolerance on interior pixels: |I_gl - I_ref| <= 3e-5 + 1e-4 * |I_ref|.  The 3e-5 is the
core suite's (llvmpipe's varying interpolation, up to 2.7e-5 of the attribute range); the
relative part is new because Cook-Torrance colours are unclamped and reach ~9 at grazing
highlights here, and S's float32 error is relative (tests/gl/test_twins.py ct_tolerance).
Measured: at most 0.73 of this bound (324 renders: 6 meshes, both projections).
"""
import dataclasses

import helpers
import numpy as np
import pytest
from helpers import float_error_ratio

import glshade as gs
from glshade import lighting
from glshade.brdf import models as brdf
from glshade.plan.culling import beckmann_peak, lights_for, specular_peak

SHADINGS = ("flat", "gouraud", "phong")
LIGHTS = ("point", "directional", "spot", "mixed16")
ROUGHNESS = (0.1, 0.3, 0.6)
KS = (1.0, 0.9, 0.8)       # a dielectric's specular is F itself: ks = 1 (slightly tinted)


def ct_scene(mesh="ico3", lights="point", projection="perspective", roughness=0.3,
             fresnel="exact", ior=1.5, **material):
    """helpers.scene with specular_model="cook-torrance" and the mesh's material given
    ``roughness``, ``ior``, ``fresnel`` and ks = KS (or ``material`` overrides)."""
    scene = helpers.scene(mesh, lights, projection, "cook-torrance")
    m = scene.meshes[0]
    mat = dataclasses.replace(m.material, roughness=roughness, ior=ior, fresnel=fresnel,
                              **{"specular": KS, **material})
    return scene.replace(meshes=[dataclasses.replace(m, material=mat)])


def check_gl_vs_reference(renderer, scene, shading):
    gl = renderer.render(scene, shading)
    ref = gs.render_reference(scene, shading, renderer.size)
    assert gl.mask.sum() > 2000
    report = gs.assert_close(gl, ref)          # the accuracy targets (docs/design.md)
    assert report.interior.pixels > 1000
    assert gl.keys == ref.keys and gl.keys[0].specular_model == "cook-torrance"
    assert float_error_ratio(gl, ref) <= 1.0
    return gl, ref


# --- the renderer's term is pi * f_CT * cos(theta_i) of glshade.brdf -------------------------

def unit(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


@pytest.mark.parametrize("fresnel", ["exact", "schlick"])
@pytest.mark.parametrize("m, ior", [(0.05, 1.5), (0.3, 1.33), (0.6, 2.4), (1.2, 1.5)])
def test_term_equals_pi_f_cos_of_the_brdf(m, ior, fresnel):
    """kd*diffuse + ks*specular (glshade.lighting) == pi * f_CT(L, V) * max(N.L, 0)
    (glshade.brdf.shading_term) wherever N.V > 1e-4, where the renderer's N.V clamp is idle."""
    rng = np.random.default_rng(11)
    N, L, V = unit(rng, 50000), unit(rng, 50000), unit(rng, 50000)
    L[:25000] = 2 * np.sum(N * V, 1, keepdims=True)[:25000] * N[:25000] - V[:25000] \
        + m * rng.normal(size=(25000, 3))
    L /= np.linalg.norm(L, axis=1, keepdims=True)
    kd, ks = 0.6, 0.7
    ours = kd * lighting.diffuse(N, L) + ks * lighting.specular(N, L, V, 32.0, "cook-torrance",
                                                                m, ior, fresnel)
    theirs = brdf.shading_term("cook-torrance", L, V, normal=N, kd=kd, ks=ks, m=m, ior=ior,
                               fresnel=fresnel)
    seen = np.sum(N * V, 1) > 1e-4
    assert (ours - kd * lighting.diffuse(N, L) > 0.05).sum() > 100, "highlights must be sampled"
    np.testing.assert_allclose(ours[seen], theirs[seen], rtol=1e-10, atol=1e-14)


# --- the culling bound ------------------------------------------------------------------------

@pytest.mark.parametrize("m", [0.05, 0.3, 0.6, 0.9, 1.5])
def test_specular_peak_bounds_s_and_is_attained(m):
    mat = gs.Material(roughness=m, ior=1.5)
    bound = specular_peak(mat, "cook-torrance")
    rng = np.random.default_rng(12)
    N, V = unit(rng, 50000), unit(rng, 50000)
    L = 2 * np.sum(N * V, 1, keepdims=True) * N - V + m * rng.normal(size=(50000, 3))
    L /= np.linalg.norm(L, axis=1, keepdims=True)
    for fresnel in ("exact", "schlick"):
        assert lighting.cook_torrance(N, L, V, m, 1.5, fresnel).max() <= bound
    angles = np.linspace(0, np.pi / 2 - 1e-6, 200001)            # Beckmann's own maximum
    t2 = np.tan(angles) ** 2
    lobe = np.exp(-t2 / m ** 2) * (1 + t2) ** 2 / m ** 2
    assert lobe.max() <= beckmann_peak(m) * (1 + 1e-12) and lobe.max() >= beckmann_peak(m) * 0.999
    if m <= 0.6:      # grazing mirror incidence, H = N, N.V = N.L = 1e-4: S = F * bound
        V0 = np.array([np.sqrt(1 - 1e-8), 0, 1e-4])
        s = lighting.cook_torrance([0, 0, 1.0], V0 * [-1, 1, 1], V0, m, 1.5)
        assert 0.999 * bound <= s <= bound
    assert specular_peak(mat, "phong") == specular_peak(mat, "blinn") == 1.0


def test_culling_keeps_lights_only_cook_torrance_can_see():
    """A light too weak for S <= 1 (phong / blinn) can still reach the threshold through the
    grazing Cook-Torrance peak; one that cannot reach the mesh at all is dropped either way."""
    faint = gs.PointLight(position=(1000.0, 0, 0), attenuation=(0, 0, 1))   # att 1e-6
    miss = gs.SpotLight(position=(0, 0, 4), direction=(0, 1, 0), cutoff=10.0)
    ct = ct_scene("ico3").replace(lights=[faint, miss])
    assert lights_for(ct, ct.meshes[0]) == (faint,)
    assert lights_for(ct.replace(specular_model="blinn"), ct.meshes[0]) == ()
    dull = ct.replace(meshes=[dataclasses.replace(ct.meshes[0], material=gs.Material(
        specular=0.0, roughness=0.1))])
    assert lights_for(dull, dull.meshes[0]) == ()


# --- material, key and skips ------------------------------------------------------------------

@pytest.mark.parametrize("field, bad, words", [
    ("roughness", 0.0, ">= 0.001"), ("roughness", 5e-4, ">= 0.001"),
    ("roughness", float("nan"), "finite"), ("ior", 1.0, "> 1"), ("ior", 0.5, "> 1"),
    ("fresnel", "fast", "exact, schlick")])
def test_material_validation(field, bad, words):
    with pytest.raises(gs.SceneError, match=f"^{field}: .*{words}"):
        gs.Material(**{field: bad})
    assert gs.Material(roughness=1e-3, ior=1.0001, fresnel="schlick").roughness == 1e-3


def test_key_carries_the_model_and_fresnel_and_ignores_ns(renderer):
    scene = ct_scene("ico3", "point", roughness=0.2, shininess=0.0)
    (key,) = renderer.render(scene, "phong").keys
    assert key.specular_model == "cook-torrance" and key.fresnel == "exact"
    assert not key.shininess_zero, "ns = 0 must not switch Cook-Torrance to S = 1"
    assert "#define SPECULAR_COOK_TORRANCE 1" in key.prelude()
    other_ns = renderer.render(ct_scene("ico3", "point", roughness=0.2, shininess=50.0), "phong")
    np.testing.assert_array_equal(renderer.render(scene, "phong").color, other_ns.color)
    schlick = renderer.render(ct_scene("ico3", "point", roughness=0.2, fresnel="schlick"))
    assert schlick.keys[0].fresnel == "schlick" and "#define FRESNEL_SCHLICK 1" in \
        schlick.keys[0].prelude()
    phong = gs.variant_key(scene.replace(specular_model="phong"), scene.meshes[0], "phong")
    assert phong.fresnel == "" and phong.shininess_zero      # unused Fresnel: one program


def test_no_specular_when_ks_is_zero(renderer):
    scene = ct_scene("ico3", "spot", specular=0.0)
    gl, _ = check_gl_vs_reference(renderer, scene, "phong")
    assert not gl.keys[0].specular
    blinn = renderer.render(scene.replace(specular_model="blinn"), "phong")
    np.testing.assert_array_equal(gl.color, blinn.color)     # diffuse only: the same image


@pytest.mark.parametrize("shading", SHADINGS)
def test_general_program_gives_the_same_image(renderer, shading):
    scene = ct_scene("ico3", "mixed16", roughness=0.1)
    special = renderer.render(scene, shading)
    general = renderer.render(scene, shading, specialize=False)
    assert general.keys[0].specular_model == "cook-torrance" and general.keys[0].n_point >= 8
    gs.assert_close(general, special)


@pytest.mark.parametrize("wrong", [{"roughness": 0.31}, {"ior": 1.52}, {"fresnel": "schlick"}])
def test_wrong_parameters_fail(renderer, wrong):
    scene = ct_scene("ico3", "directional")
    gl = renderer.render(scene, "phong")
    bad = gs.render_reference(ct_scene("ico3", "directional", **{"roughness": 0.3, **wrong}),
                              "phong", renderer.size)
    with pytest.raises(AssertionError, match="interior"):
        gs.assert_close(gl, bad)


# --- GL against the reference -----------------------------------------------------------------

@pytest.mark.parametrize("roughness", ROUGHNESS)
@pytest.mark.parametrize("lights", LIGHTS)
@pytest.mark.parametrize("shading", SHADINGS)
def test_sphere_matches_reference(renderer, shading, lights, roughness):
    check_gl_vs_reference(renderer, ct_scene("ico3", lights, roughness=roughness), shading)


@pytest.mark.parametrize("roughness", ROUGHNESS)
@pytest.mark.parametrize("lights", LIGHTS[:3])
@pytest.mark.parametrize("shading", SHADINGS)
def test_sphere_orthographic_matches_reference(renderer, shading, lights, roughness):
    scene = ct_scene("ico3", lights, "orthographic", roughness=roughness)
    check_gl_vs_reference(renderer, scene, shading)


@pytest.mark.parametrize("mesh, lights, roughness",
                         [(mesh, lights, r) for mesh in ("torus", "file")
                          for lights, r in zip(LIGHTS, ROUGHNESS + (0.1,), strict=False)])
@pytest.mark.parametrize("shading", SHADINGS)
def test_torus_and_knot_match_reference(renderer, shading, mesh, lights, roughness):
    check_gl_vs_reference(renderer, ct_scene(mesh, lights, roughness=roughness), shading)


@pytest.mark.parametrize("lights", ["point", "spot"])
@pytest.mark.parametrize("shading", ["gouraud", "phong"])
def test_schlick_matches_reference(renderer, shading, lights):
    scene = ct_scene("ico3", lights, roughness=0.2, fresnel="schlick", ior=2.4)
    check_gl_vs_reference(renderer, scene, shading)

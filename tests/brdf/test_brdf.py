"""glshade.brdf.models: hand-computed values, the glshade equivalence, reciprocity, albedo limits,
lobe meshes and the command line."""
import sys
import warnings

import numpy as np
import pytest

import glshade as gs
from glshade import lighting
from glshade.brdf import command as brdf_command
from glshade.brdf import models as brdf
from glshade.brdf.checks import (
    albedo,
    albedo_with_error,
    first_violation,
    incoming,
    mirror,
    reciprocity,
)
from glshade.brdf.plots import hemisphere_directions, lobe_mesh, lobe_scene

PI = np.pi
Z = np.array([0.0, 0.0, 1.0])
W60 = np.array([np.sin(PI / 3), 0.0, 0.5])           # 60 deg from N in the xz-plane


def snell_fresnel(theta, n):
    """Unpolarised reflectance from Snell's law and the s/p amplitudes (textbook form)."""
    ci = np.cos(theta)
    ct = np.sqrt(1.0 - (np.sin(theta) / n) ** 2)
    rs = (ci - n * ct) / (ci + n * ct)
    rp = (n * ci - ct) / (n * ci + ct)
    return 0.5 * (rs * rs + rp * rp)


def random_pairs(n, seed=3):
    rng = np.random.default_rng(seed)
    v = rng.normal(size=(3, n, 3))
    v /= np.linalg.norm(v, axis=-1, keepdims=True)
    N, L, V = v
    L = np.where((np.sum(N * L, -1) < 0)[:, None], -L, L)
    V = np.where((np.sum(N * V, -1) < 0)[:, None], -V, V)
    return N, L, V


# ---------------------------------------------------------------- hand-computed values

@pytest.mark.parametrize("ns", [1.0, 7.0, 40.0])
def test_phong_family_hand_values(ns):
    kd, ks = 0.3, 0.5
    assert brdf.lambert(W60, Z, kd=kd) == pytest.approx(kd / PI, rel=1e-14)
    # wi at 60 deg, wo = N: cos(alpha) = R.N = cos 60 = 0.5; H at 30 deg: N.H = cos 30
    assert brdf.phong(W60, Z, kd, ks, ns) == pytest.approx((kd + ks * 0.5 ** ns / 0.5) / PI,
                                                           rel=1e-13)
    assert brdf.blinn_phong(W60, Z, kd, ks, ns) == pytest.approx(
        (kd + ks * np.cos(PI / 6) ** ns / 0.5) / PI, rel=1e-13)
    assert brdf.modified_phong(W60, Z, kd, ks, ns) == pytest.approx(
        kd / PI + ks * (ns + 2) / (2 * PI) * 0.5 ** ns, rel=1e-13)
    assert brdf.normalized_blinn_phong(W60, Z, kd, ks, ns) == pytest.approx(
        kd / PI + ks * (ns + 8) / (8 * PI) * np.cos(PI / 6) ** ns, rel=1e-13)
    # at the mirror direction every lobe is at its peak (cos alpha = N.H = 1)
    assert brdf.phong(W60, mirror(W60), kd, ks, ns) == pytest.approx((kd + 2 * ks) / PI)
    assert brdf.modified_phong(W60, mirror(W60), 0, 1, ns) == pytest.approx((ns + 2) / (2 * PI))


def test_cook_torrance_hand_values():
    m, n = 0.5, 1.5
    # mirror at 60 deg: H = N, D = 1/(pi m^2), V.H = 0.5, G = min(1, 2, 2) = 1
    f = brdf.cook_torrance(W60, mirror(W60), kd=0, ks=1, m=m, fresnel="exact", ior=n)
    assert snell_fresnel(PI / 3, n) == pytest.approx(0.0891867, abs=1e-7)
    assert f == pytest.approx(snell_fresnel(PI / 3, n) / (PI * m * m), rel=1e-13)
    # retro-reflection at 60 deg: H = wi, N.H = 0.5 (tan^2 = 3), V.H = 1 (Schlick F = F0),
    # G = min(1, 2*0.5*0.5/1) = 0.5, denominator 4*0.5*0.5
    d = np.exp(-3 / m ** 2) / (PI * m * m * 0.5 ** 4)
    f = brdf.cook_torrance(W60, W60, kd=0.2, ks=1, m=m, fresnel="schlick", f0=0.04)
    assert f == pytest.approx(0.2 / PI + 0.04 * d * 0.5 / 1.0, rel=1e-13)
    assert brdf.f0_from_ior(1.5) == pytest.approx(0.04)


def test_fresnel_forms():
    theta = np.radians(np.linspace(0, 89.9, 50))
    for n in (1.33, 1.5, 2.4):
        assert np.allclose(brdf.fresnel_dielectric(np.cos(theta), n), snell_fresnel(theta, n),
                           rtol=1e-12, atol=1e-15)
        assert brdf.fresnel_dielectric(1.0, n) == pytest.approx(brdf.f0_from_ior(n))
        schlick = brdf.fresnel_schlick(np.cos(theta), brdf.f0_from_ior(n))
        # an approximation: measured max |error| 0.060, 0.036, 0.074 near 84-85 deg
        assert np.max(np.abs(schlick - snell_fresnel(theta, n))) < 0.08
    assert brdf.fresnel_dielectric(0.1, 1 / 1.5) == 1.0          # total internal reflection
    assert brdf.fresnel_schlick(0.0, 0.04) == pytest.approx(1.0)


@pytest.mark.parametrize("m", [0.05, 0.3, 1.0])
def test_beckmann_is_normalised(m):
    """The pi lives in D: integral of D(h) cos(theta_h) dwh over the hemisphere = 1."""
    x, w = np.polynomial.legendre.leggauss(200)
    mu, w = 0.5 * (x + 1), 0.5 * w
    assert 2 * PI * np.sum(brdf.beckmann(mu, m) * mu * w) == pytest.approx(1.0, abs=1e-10)


def test_below_horizon_is_zero_and_finite():
    below = np.array([0.6, 0.0, -0.8])
    grazing = np.array([1.0, 0.0, 0.0])
    for name in brdf.MODELS:
        f = brdf.evaluate(name, np.stack([below, Z, grazing, W60]),
                          np.stack([Z, below, W60, -W60]))
        assert np.all(f == 0.0), name
        assert np.all(np.isfinite(brdf.evaluate(name, W60, np.stack([Z, W60, mirror(W60)]))))


def test_given_normal_equals_local_frame():
    rot = np.linalg.qr(np.random.default_rng(1).normal(size=(3, 3)))[0]
    wi, wo = incoming(np.array([10.0, 50.0, 80.0])), mirror(incoming(np.array([20.0, 5, 70])))
    for name in brdf.MODELS:
        local = brdf.evaluate(name, wi, wo)
        world = brdf.evaluate(name, wi @ rot.T, wo @ rot.T, normal=rot[:, 2])
        assert np.allclose(local, world, rtol=1e-12, atol=0), name


def test_evaluate_rejects_unknown_names():
    with pytest.raises(ValueError, match="not one of"):
        brdf.evaluate("torrance", Z, Z)
    with pytest.raises(ValueError, match="unknown parameter"):
        brdf.evaluate("phong", Z, Z, roughness=0.1)
    with pytest.raises(ValueError, match="fresnel"):
        brdf.evaluate("cook-torrance", Z, Z, fresnel="fast")


# ---------------------------------------------------------------- the glshade equivalence

@pytest.mark.parametrize("model,func", [("phong", brdf.phong), ("blinn", brdf.blinn_phong)])
@pytest.mark.parametrize("ns", [0.0, 1.0, 7.5, 64.0])
def test_pi_f_cos_is_glshade_shading(model, func, ns):
    """pi * f(L, V) * (N.L) == kd*diffuse(N, L) + ks*specular(N, L, V) of glshade.lighting."""
    N, L, V = random_pairs(5000)
    kd, ks = 0.6, 0.3
    ours = PI * func(L, V, kd, ks, ns, normal=N) * np.sum(N * L, -1)
    theirs = kd * lighting.diffuse(N, L) + ks * lighting.specular(N, L, V, ns, model)
    assert np.allclose(ours, theirs, rtol=1e-12, atol=1e-15)


# ---------------------------------------------------------------- reciprocity

def test_classic_models_are_not_reciprocal():
    for name in ("phong", "blinn-phong"):
        absolute, relative = reciprocity(name, 20_000, ns=10.0)
        assert absolute > 1.0 and relative > 0.5, name
    # the ratio is exactly cos(theta_o)/cos(theta_i) for the specular part
    a, b = brdf.phong(W60, Z, 0, 1, 3), brdf.phong(Z, W60, 0, 1, 3)
    assert b / a == pytest.approx(0.5)


@pytest.mark.parametrize("name,params", [
    ("lambert", {}), ("modified-phong", {"ns": 10.0}), ("normalized-blinn-phong", {"ns": 50.0}),
    ("cook-torrance", {"m": 0.2, "fresnel": "exact"}),
    ("cook-torrance", {"m": 0.5, "fresnel": "schlick"}), ("cook-torrance", {"fresnel": "none"})])
def test_physical_models_are_reciprocal(name, params):
    absolute, relative = reciprocity(name, 20_000, **params)
    assert absolute <= 1e-12 and relative <= 1e-12


# ---------------------------------------------------------------- albedo

def test_lambert_albedo_is_kd():
    assert np.allclose(albedo("lambert", np.arange(0, 90, 8), 32, kd=0.7), 0.7, atol=1e-13)


@pytest.mark.parametrize("ns", [1.0, 10.0, 100.0])
def test_normalised_albedo_at_normal_incidence(ns):
    """Modified Phong: exactly kd + ks (<= 1 for kd + ks <= 1, to the 1e-9 quadrature error).
    Normalised Blinn-Phong: the closed form (ns+8)(ns+2^(-ns/2))/((ns+2)(ns+4)) per unit ks,
    which exceeds 1 by up to 7.52 % (ns ~ 8.8): the (ns+8)/(8 pi) factor is approximate."""
    assert albedo("modified-phong", [0.0], 128, kd=0.2, ks=0.8, ns=ns)[0] == \
        pytest.approx(1.0, abs=1e-9)
    exact = (ns + 8) * (ns + 2 ** (-ns / 2)) / ((ns + 2) * (ns + 4))
    nbp = albedo("normalized-blinn-phong", [0.0], 128, kd=0.0, ks=1.0, ns=ns)[0]
    assert nbp == pytest.approx(exact, abs=1e-9) and 1.0 < nbp <= 1.0753
    for m in (0.1, 0.3, 0.6):                      # Cook-Torrance with F = 1: G only loses
        assert albedo("cook-torrance", [0.0], 128, m=m, fresnel="none")[0] <= 1.0 + 1e-6


def test_modified_phong_albedo_never_exceeds_kd_plus_ks():
    rho, err = albedo_with_error("modified-phong", np.arange(0, 90, 6), 64, kd=0.1, ks=0.9,
                                 ns=1.0)
    assert rho.max() <= 1.0 + 1e-5 and err.max() < 1e-4


def test_classic_phong_albedo_and_its_violation():
    """rho_s(0) = 2 ks/(ns+2) analytically; with 1/(N.L) the albedo grows without bound at
    grazing incidence: glshade's default material (ka+kd+ks = 1) passes 1 only past 89.8 deg."""
    for ns in (1.0, 10.0):
        assert albedo("phong", [0.0], 64, ks=1.0, ns=ns)[0] == pytest.approx(2 / (ns + 2))
    assert albedo("phong", [89.0], 128, ks=1.0, ns=1.0)[0] > 10.0
    theta = first_violation("phong", 64, kd=0.6, ks=0.3, ns=32.0)
    assert 89.7 < theta < 89.9


def test_cook_torrance_small_roughness_is_a_mirror():
    """m -> 0: the lobe concentrates at the mirror direction and the albedo tends to the
    Fresnel reflectance of a smooth surface."""
    from glshade.brdf.checks import hemisphere_rule
    wo, weights = hemisphere_rule(384)
    wi = incoming(30.0)
    near = np.degrees(np.arccos(np.clip(wo @ mirror(wi), -1, 1))) < 5.0
    fractions = []
    for m in (0.02, 0.3):
        f = brdf.cook_torrance(wi[None], wo, m=m, fresnel="exact") * weights
        fractions.append(f[near].sum() / f.sum())
        if m == 0.02:
            assert f.sum() == pytest.approx(snell_fresnel(PI / 6, 1.5), rel=2e-3)
    assert fractions[0] > 0.99 and fractions[1] < 0.3
    assert np.argmax(brdf.cook_torrance(wi[None], wo, m=0.02)) == np.argmax(wo @ mirror(wi))


# ---------------------------------------------------------------- lobes and the command

def test_hemisphere_mesh_and_lobe_mesh():
    dirs, faces = hemisphere_directions(32)
    assert np.allclose(np.linalg.norm(dirs, axis=1), 1.0) and dirs[:, 2].min() > -1e-12
    p = dirs[faces]
    outward = np.sum(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]) * p.mean(1), -1)
    assert np.all(outward > 0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", gs.MeshWarning)
        mesh = lobe_mesh("cook-torrance", {"m": 0.2}, 40.0, grid=48)
    r = np.linalg.norm(mesh.positions, axis=1)
    assert r.max() == pytest.approx(1.0) and mesh.positions[:, 2].min() > -1e-12


def test_lobe_renders(renderer):
    frame = renderer.render(lobe_scene("modified-phong", {"ns": 20.0}, 45.0, grid=32), "phong")
    lobe = frame.color[frame.mask]
    assert np.all(np.isfinite(frame.color)) and 0.05 < frame.mask.mean() < 0.9
    assert np.ptp(lobe[:, 0]) > 0.2                           # shaded, not a flat silhouette


def test_cli_table_and_errors(capsys):
    assert brdf_command.main(["table", "--order", "8", "--pairs", "500"]) == 0
    out = capsys.readouterr().out
    assert "| cook-torrance | m=0.3, F=exact |" in out and "ρ > 1 from" in out
    assert brdf_command.main(["plot", "phong", "--param", "ns"]) == 2
    assert brdf_command.main(["plot", "phong", "--param", "rough=1"]) == 2
    assert brdf_command.main(["plot", "torrance"]) == 2   # neither a model nor a file


def test_plot_needs_matplotlib_and_says_so(monkeypatch, tmp_path, capsys):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    assert brdf_command.main(["plot", "lambert", "-o", str(tmp_path / "x.png")]) == 2
    assert "matplotlib is needed" in capsys.readouterr().err


def test_plot_writes_png(tmp_path):
    import matplotlib  # noqa: F401  (in the test extra: missing means a broken install, not a skip)

    from glshade.brdf.plots import plot_model
    out = plot_model("cook-torrance", {"m": 0.3}, 45.0, tmp_path / "ct.png", size=96)
    assert out.stat().st_size > 10_000


def test_shading_term_is_the_glshade_bracket():
    N, L, V = random_pairs(2000, seed=5)
    ours = brdf.shading_term("phong", L, V, normal=N, kd=0.6, ks=0.3, ns=32.0)
    theirs = 0.6 * lighting.diffuse(N, L) + 0.3 * lighting.specular(N, L, V, 32.0, "phong")
    assert np.allclose(ours, theirs, rtol=1e-12, atol=1e-15)
    # Cook-Torrance: ks*S = F * exp(-tan^2/m^2)/(m^2 cos^4) * G / (4 N.V), no pi anywhere
    m, nv = 0.4, np.sum(N * V, -1)
    h = brdf.half_vector(L, V)
    nh, vh = np.sum(N * h, -1), np.sum(V * h, -1)
    s = (brdf.fresnel_dielectric(vh, 1.5) * np.exp(-(1 / nh ** 2 - 1) / m ** 2) / (m * m * nh ** 4)
         * np.minimum(1, 2 * nh * np.minimum(nv, np.sum(N * L, -1)) / vh) / (4 * nv))
    assert np.allclose(brdf.shading_term("cook-torrance", L, V, normal=N, m=m), s, rtol=1e-11)

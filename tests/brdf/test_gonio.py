"""Virtual gonioreflectometer against its closed-form answers.

Agreement criterion throughout: z = (C_sim - C_exact) / se per coefficient, se from the batch
variance (32 batches); "agrees" means max |z| < 5 and mean z^2 < 2 over all coefficients.
(For a few hundred coefficients a correct estimator gives max |z| ~ 3.)"""
import math

import numpy as np
import pytest

from glshade.brdf import analytic as A
from glshade.brdf import gonio as G
from glshade.brdf import micro, sh

L = 6
RAYS = 200_000


def zdiv(diff, se):
    """diff / se; entries with se = 0 (a sample value that is constant, e.g. B_0[0, 0] of the
    Lambertian plane) give 0 if the difference is at round-off level, else inf."""
    diff = np.asarray(diff)
    se = np.asarray(se)
    live = se > 1e-13                      # below: the sample value is constant up to round-off
    safe = np.where(live, se, 1.0)
    return np.where(live, diff / safe, np.where(np.abs(diff) < 1e-12, 0.0, np.inf))


def z_scores(res, exact):
    return zdiv(res.C - exact, res.se)


def agrees(z):
    return float(np.max(np.abs(z))) < 5.0 and float(np.mean(z * z)) < 2.0


def test_erf_against_math():
    x = np.linspace(-7, 27, 5001)
    ref = np.array([math.erfc(v) for v in x])
    assert np.max(np.abs(A.erfc(x) - ref) / ref) < 1e-10
    ref = np.array([math.erf(v) for v in x])
    assert np.max(np.abs(A.erf(x) - ref)) < 1e-14


def test_quadrature_reference_matches_closed_form_lambert():
    """The quadrature projection used as the oracle reproduces (rho/pi) a a^T."""
    ex = G.lambert_matrix(0.7, L)
    q = G.project_isotropic(lambda a, b: A.lambert(a, b, 0.7), L, 32, 64)
    assert np.max(np.abs(q - ex)) < 1e-12
    assert abs(ex[0] - 0.7 / 4) < 1e-14      # a_0 = int Y_00 cos = sqrt(pi)/2: B_00 = rho/4


@pytest.fixture(scope="module")
def lambert_res():
    return G.simulate(micro.LambertPlane(0.5), L=L, rays=RAYS, seed=11)


def test_lambert_plane_within_predicted_error(lambert_res):
    res = lambert_res
    ex = G.lambert_matrix(0.5, L)
    pse = G.lambert_predicted_se(0.5, L, RAYS)
    z = zdiv(res.C - ex, pse)
    assert np.max(np.abs(z)) < 5.0 and np.mean(z * z) < 1.5
    # the batch error estimate agrees with the prediction from the ray count
    ratio = np.median(res.se[1:] / pse[1:])       # entry 0 is exact (constant sample)
    assert 0.75 < ratio < 1.25
    assert res.max_se() < 2e-3
    # the estimate is not trivially exact (only B_0[0, 0], a constant sample, is)
    assert 0 < np.max(np.abs(res.C - ex)) < 5 * pse.max()


def test_lambert_wrong_albedo_is_detected(lambert_res):
    z = z_scores(lambert_res, G.lambert_matrix(0.49, L))
    assert not agrees(z)


def test_full_and_reduced_estimators_agree():
    res = G.simulate(micro.LambertPlane(0.5), L=3, rays=100_000, seed=5, isotropic=False)
    assert res.C.shape == (16, 16)
    z = zdiv(sh.full_to_iso(res.C, 3) - G.lambert_matrix(0.5, 3), sh.full_to_iso(res.se, 3))
    assert agrees(z)


@pytest.fixture(scope="module")
def beckmann_runs():
    m = 1.0
    out = {}
    for masking in ("uncorrelated", "height-correlated"):
        geo = micro.BeckmannMicrosurface(m, bounces="single", masking=masking)
        out[masking] = G.simulate(geo, L=L, rays=RAYS, seed=21)
    out["v"] = G.simulate(micro.VGrooves(m, bounces="single"), L=L, rays=RAYS, seed=22)
    out["exact"] = {g: G.project_isotropic(lambda a, b, g=g: A.microfacet(a, b, m, g), L, 48, 96)
                    for g in ("smith", "smith-correlated", "v-cavity")}
    return out


def test_beckmann_single_bounce_matches_smith(beckmann_runs):
    r, ex = beckmann_runs["uncorrelated"], beckmann_runs["exact"]
    assert agrees(z_scores(r, ex["smith"]))
    assert r.max_se() < 2e-3


def test_beckmann_height_correlated_matches_correlated_smith(beckmann_runs):
    r, ex = beckmann_runs["height-correlated"], beckmann_runs["exact"]
    assert agrees(z_scores(r, ex["smith-correlated"]))


def test_masking_variants_are_distinguished(beckmann_runs):
    """The checks can fail: each simulation disagrees with the other G's."""
    ex = beckmann_runs["exact"]
    assert not agrees(z_scores(beckmann_runs["uncorrelated"], ex["smith-correlated"]))
    assert not agrees(z_scores(beckmann_runs["height-correlated"], ex["smith"]))
    assert not agrees(z_scores(beckmann_runs["uncorrelated"], ex["v-cavity"]))
    assert not agrees(z_scores(beckmann_runs["v"], ex["smith"]))


def test_vgrooves_single_bounce_matches_vcavity(beckmann_runs):
    assert agrees(z_scores(beckmann_runs["v"], beckmann_runs["exact"]["v-cavity"]))


def test_reciprocity_exact(beckmann_runs):
    for key in ("uncorrelated", "v"):
        C = beckmann_runs[key].full()
        assert np.array_equal(C, C.T)
    r = G.simulate(micro.BrushedMetal(), L=3, rays=20_000, seed=1)
    assert r.C.shape == (16, 16) and np.array_equal(r.C, r.C.T)


@pytest.mark.parametrize("geo", [micro.BrushedMetal(depth=0.6),
                                 micro.VGrooves(0.8, bounces="multi")],
                         ids=["brushed-metal", "v-grooves-multi"])
def test_simulation_reciprocal_before_symmetrisation(geo):
    """Physics check: without the symmetrisation step, C - C^T is zero within MC error
    (se of the difference <= se_jk + se_kj); and it is not identically zero."""
    r = G.simulate(geo, L=4, rays=60_000, seed=3, symmetrise=False)
    C, se = r.full(), (sh.iso_to_full(r.se, 4) if r.isotropic else r.se)
    asym = C - C.T
    bound = se + se.T
    off = ~np.eye(len(C), dtype=bool) & (bound > 0)
    assert np.max(np.abs(asym[off]) / bound[off]) < 5.0
    assert np.max(np.abs(asym)) > 0.0


GEOMS = [
    micro.LambertPlane(0.8),
    micro.BeckmannMicrosurface(0.6, bounces="multi"),
    micro.BeckmannMicrosurface(0.6, bounces="multi", masking="height-correlated"),
    micro.BeckmannMicrosurface(0.6, bounces="single"),
    micro.VGrooves(0.6, bounces="multi"),
    micro.VGrooves(0.6, bounces="single"),
    micro.BrushedMetal(depth=0.5),
]


@pytest.mark.parametrize("geo", GEOMS, ids=lambda g: f"{g.name}-{g.params().get('bounces')}")
def test_white_furnace(geo):
    c, alb, se = G.white_furnace(geo, rays_per_bin=5_000, bins=6, seed=3)
    assert np.all(alb <= 1.0 + 4 * se + 1e-12)
    if isinstance(geo, micro.LambertPlane):
        np.testing.assert_allclose(alb, 0.8)
    elif geo.params()["bounces"] == "multi" and geo.params().get("reflectance", 1.0) == 1.0:
        assert np.all(alb == 1.0)          # lossless mirrors: every ray escapes
    elif geo.params()["bounces"] == "single":
        assert np.all(alb < 0.99)          # single bounce loses energy at every angle


def test_white_furnace_from_matrix():
    """The matrix's own directional albedo int K_L dwo / cos(theta_i) of a lossless surface
    equals the band-L projection of max(cos, 0) divided by cos (albedo exactly 1 before
    truncation; the +-2 % wiggle is the SH truncation in wi, not an energy gain)."""
    c = np.linspace(0.3, 1.0, 8)
    z, w = sh.gauss_legendre(200, 0.0, 1.0)
    coef = 2 * math.pi * (sh.zonal_eval(z, L) * (w * z)[:, None]).sum(0)
    truncated = sh.zonal_eval(c, L) @ coef / c
    r = G.simulate(micro.VGrooves(0.6, bounces="multi"), L=L, rays=100_000, seed=4)
    a = r.directional_albedo(c)
    assert np.max(np.abs(a - truncated)) < 0.012
    assert abs(r.albedo - 1.0) < 1e-12 and r.lost == 0


def test_exit_directions_are_above_the_surface():
    rng = np.random.default_rng(0)
    wi = micro.sample_cosine(20_000, rng)
    for geo in GEOMS:
        wo, w, nb = geo.trace(wi, rng)
        live = w > 0
        assert np.all(wo[live, 2] >= 0.0)
        np.testing.assert_allclose(np.linalg.norm(wo[live], axis=1), 1.0, atol=1e-12)
        assert np.all(nb[live] >= 1)


def test_seed_reproducibility():
    geo = micro.BeckmannMicrosurface(0.5, bounces="multi")
    a = G.simulate(geo, L=4, rays=6_000, seed=7, batches=4, chunk=1_000)
    b = G.simulate(geo, L=4, rays=6_000, seed=7, batches=4, chunk=1_000)
    c = G.simulate(geo, L=4, rays=6_000, seed=8, batches=4, chunk=1_000)
    assert np.array_equal(a.C, b.C) and np.array_equal(a.se, b.se)
    assert not np.array_equal(a.C, c.C)


def test_save_load_round_trip(tmp_path):
    calls = []
    r = G.simulate(micro.BrushedMetal(), L=3, rays=4_000, seed=2, batches=4,
                   progress=lambda d, t: calls.append((d, t)))
    assert calls[-1] == (4_000, 4_000)
    p = r.save(tmp_path / "bm.npz")
    q = G.GonioResult.load(p)
    assert np.array_equal(q.C, r.C) and np.array_equal(q.se, r.se)
    assert (q.L, q.isotropic, q.geometry, q.params, q.rays, q.seed) == \
        (r.L, r.isotropic, r.geometry, r.params, r.rays, r.seed)
    bad = tmp_path / "bad.npz"
    bad.write_bytes(p.read_bytes()[:100])
    with pytest.raises(ValueError, match="bad.npz"):
        G.GonioResult.load(bad)


def test_evaluate_band_limited_kernel_exactly():
    """K = cos_i cos_o = (4 pi/3) Y_10 Y_10 (f = 1): evaluation reproduces f = 1."""
    L2 = 3
    C = np.zeros((16, 16))
    C[2, 2] = 4 * math.pi / 3
    rng = np.random.default_rng(0)
    wi = micro.sample_cosine(1000, rng)
    wo = micro.sample_cosine(1000, rng)
    ok = (wi[:, 2] > 0.05) & (wo[:, 2] > 0.05)
    f = G.evaluate_matrix(C, L2, wi, wo)
    np.testing.assert_allclose(f[ok], 1.0, rtol=1e-12)
    below = wo * np.array([1, 1, -1])
    assert np.all(G.evaluate_matrix(C, L2, wi, below) == 0.0)


def test_grazing_ringing_bounded():
    """Exact Lambert C at L = 8: f >= 0 and finite everywhere, <= max K_L / cos_min^2 at
    grazing angles, and within 10 % of rho/pi for theta <= 60 deg."""
    L8, rho = 8, 0.6
    C = sh.iso_to_full(G.lambert_matrix(rho, L8), L8)
    t = np.radians(np.linspace(0, 90, 91))
    ti, to = np.meshgrid(t, t, indexing="ij")
    wi = np.stack([np.sin(ti), 0 * ti, np.cos(ti)], -1)
    wo = np.stack([-np.sin(to), 0 * to, np.cos(to)], -1)
    f = G.evaluate_matrix(C, L8, wi, wo, cos_min=0.05)
    kmax = np.max(G.kernel_from_matrix(C, L8, wi, wo))
    assert np.all(np.isfinite(f)) and np.all(f >= 0)
    assert np.max(f) <= kmax / 0.05 ** 2
    inner = (ti <= np.radians(60)) & (to <= np.radians(60))
    rel = np.abs(f[inner] / (rho / math.pi) - 1)
    assert rel.max() < 0.10
    assert rel.max() > 1e-3                 # truncation at L = 8 is visible


def test_bake_table():
    r = G.simulate(micro.LambertPlane(0.5), L=4, rays=20_000, seed=1)
    t = G.bake(r, n_theta=8, n_phi=16)
    assert t["table"].shape == (8, 8, 16) and t["axes"] == ("theta_i", "theta_o", "phi_d")
    assert np.all(t["table"] >= 0)
    ra = G.simulate(micro.BrushedMetal(), L=3, rays=4_000, seed=1, batches=4)
    ta = G.bake(ra, n_theta=4, n_phi=8)
    assert ta["table"].shape == (4, 8, 4, 8)


def _flat_mirror_matrix(L):
    """C_jk = int_H Y_j(w) Y_k(R w) cos dw, R = (-x, -y, z): Gauss-Legendre on z in [0, 1]."""
    z, wz = sh.gauss_legendre(16, 0.0, 1.0)
    ph = (np.arange(32) + 0.5) * (2 * math.pi / 32)
    zz, pp = np.meshgrid(z, ph, indexing="ij")
    s = np.sqrt(1 - zz * zz)
    d = np.stack([s * np.cos(pp), s * np.sin(pp), zz], -1).reshape(-1, 3)
    w = np.repeat(wz, 32) * (2 * math.pi / 32) * d[:, 2]
    return (sh.sh_eval(d, L) * w[:, None]).T @ sh.sh_eval(d * np.array([-1, -1, 1]), L)


def test_shallow_brushed_metal_is_a_flat_mirror():
    """Closed-form limit of the groove tracer (anisotropic full form): depth -> 0 gives the
    flat mirror; a real groove depth does not."""
    ex = _flat_mirror_matrix(4)
    flat = G.simulate(micro.BrushedMetal(depth=1e-5, reflectance=1.0, jitter=0.0), L=4,
                      rays=60_000, seed=4)
    assert agrees(zdiv(flat.C - ex, flat.se))
    deep = G.simulate(micro.BrushedMetal(depth=0.3, reflectance=1.0, jitter=0.0), L=4,
                      rays=20_000, seed=4)
    assert not agrees(zdiv(deep.C - ex, deep.se))


def test_progress_bar_runs(capsys):
    G.simulate(micro.LambertPlane(), L=2, rays=2_000, seed=0, batches=2, progress=True)
    assert "ray" in capsys.readouterr().err


def test_brushed_metal_is_anisotropic():
    r = G.simulate(micro.BrushedMetal(depth=0.5), L=4, rays=50_000, seed=9)
    C = r.full()
    # rotating the surface by 90 degrees about z changes the kernel (sin(2 phi)/cos(2 phi) terms)
    i = sh.sh_index(2, 2)
    assert abs(C[i, i] - C[sh.sh_index(2, -2), sh.sh_index(2, -2)]) > 10 * r.se[i, i]

"""glshade.BrdfTable (the neutral tabulated BRDF of the scene model), Material(brdf=...), and
the NumPy twins that read it (glshade.lighting.rusinkiewicz / brdf_lookup / tabulated_brdf)."""
import numpy as np
import pytest

import glshade as gs
from glshade import lighting
from glshade.brdf import merl, models
from glshade.brdf.tables import table_from_function
from glshade.model.brdf_table import bin_centres, fill_missing


def unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def test_table_validation_names_the_field():
    gs.BrdfTable(np.ones((4, 5, 6)))                       # grey is broadcast to RGB
    assert gs.BrdfTable(np.ones((4, 5, 6))).values.shape == (4, 5, 6, 3)
    bad = [(np.ones((4, 5)), "shape"), (np.ones((1, 5, 6, 3)), "2..2048"),
           (np.full((4, 5, 6, 3), np.nan), "NaN"), (-np.ones((4, 5, 6, 3)), ">= 0"),
           (np.full((4, 5, 6, 3), 1e39), "NaN or infinite"), ("abc", "numbers")]
    for values, words in bad:
        with pytest.raises(gs.SceneError, match=rf"^brdf\.values: .*{words}"):
            gs.BrdfTable(values)
    t = gs.BrdfTable(np.ones((4, 5, 6)))
    with pytest.raises(ValueError):
        t.values[0, 0, 0, 0] = 2.0                        # read-only


def test_material_accepts_tables_and_converters_only():
    table = gs.BrdfTable(np.ones((4, 5, 6)))
    assert gs.Material(brdf=table).brdf is table

    class Converts:
        def to_brdf_table(self):
            return table
    assert gs.Material(brdf=Converts()).brdf is table
    with pytest.raises(gs.SceneError, match=r"^brdf: expected a glshade.BrdfTable"):
        gs.Material(brdf=np.ones((4, 5, 6)))

    class Wrong:
        def to_brdf_table(self):
            return 3
    with pytest.raises(gs.SceneError, match="returned int"):
        gs.Material(brdf=Wrong())
    # materials stay comparable and hashable (the renderer compares scenes frame to frame)
    assert gs.Material(brdf=table) == gs.Material(brdf=table)
    assert gs.Material(brdf=table) != gs.Material(brdf=gs.BrdfTable(np.ones((4, 5, 6))))
    hash(gs.Material(brdf=table))


def test_fill_missing_takes_the_nearest_valid_theta_d_bin():
    values = np.arange(2 * 5 * 1, dtype=float).reshape(2, 5, 1, 1)
    valid = np.array([[True, True, False, False, True], [False] * 5]).reshape(2, 5, 1)
    out = fill_missing(values, valid)[..., 0, 0]
    np.testing.assert_array_equal(out[0], [0, 1, 1, 1, 4])
    np.testing.assert_array_equal(out[1], [0, 0, 0, 0, 0])   # nothing to take: 0
    valid2 = np.array([False, False, True, True, True]).reshape(1, 5, 1)
    np.testing.assert_array_equal(fill_missing(values[:1], valid2)[0, :, 0, 0], [2, 2, 2, 3, 4])


def random_pairs(rng, n):
    N = unit(rng.normal(size=(n, 3)))
    L, V = unit(rng.normal(size=(n, 3))), unit(rng.normal(size=(n, 3)))
    L = np.where(np.sum(N * L, 1, keepdims=True) < 0, -L, L)
    V = np.where(np.sum(N * V, 1, keepdims=True) < 0, -V, V)
    return N, L, V


def test_rusinkiewicz_matches_the_merl_coordinates_in_any_frame():
    """The twin's angles equal merl.half_diff's (computed in the local frame N = +z) for pairs
    about an arbitrary normal, phi_d folded to [0, pi]."""
    rng = np.random.default_rng(3)
    wi, wo = random_pairs(rng, 20000)[1:]
    wi[:, 2], wo[:, 2] = np.abs(wi[:, 2]), np.abs(wo[:, 2])
    th, _, td, pd = merl.half_diff(wi, wo)
    pd = np.where(pd < 0, pd + np.pi, pd)
    # rotate everything by a random rotation: the twin gets N, L, V in world space
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    got = lighting.rusinkiewicz(np.array([0, 0, 1.0]) @ q.T, wi @ q.T, wo @ q.T)
    np.testing.assert_allclose(got[:, 0], th, atol=1e-9)
    np.testing.assert_allclose(got[:, 1], td, atol=1e-9)
    ok = (np.sin(th) > 1e-6) & (np.sin(td) > 1e-6)
    d = np.abs(got[ok, 2] - pd[ok])
    np.testing.assert_allclose(np.minimum(d, np.pi - d), 0, atol=1e-8)
    assert np.all((got[:, 2] >= 0) & (got[:, 2] <= np.pi))
    z = lighting.rusinkiewicz(np.array([0, 0, 1.0]), np.array([0, 0, 1.0]), np.array([0, 0, 1.0]))
    np.testing.assert_array_equal(z, 0.0)                 # H = N: every degenerate angle is 0
    assert np.all(np.isfinite(lighting.rusinkiewicz(np.array([0, 0, 1.0]), np.array([1.0, 0, 0]),
                                                    np.array([-1.0, 0, 0]))))


def test_lookup_is_exact_at_bin_centres_and_linear_between():
    rng = np.random.default_rng(4)
    values = rng.uniform(0, 2, (6, 7, 8, 3))
    th, td, pd = bin_centres((6, 7, 8))
    i, j, k = rng.integers(0, 6, 500), rng.integers(0, 7, 500), rng.integers(0, 8, 500)
    got = lighting.brdf_lookup(np.stack([th[i], td[j], pd[k]], -1), values)
    np.testing.assert_allclose(got, values[i, j, k], rtol=1e-12)
    # halfway between two phi_d centres, and across the wrap (phi_d = 0 is between k = 7 and 0)
    mid = lighting.brdf_lookup(np.array([th[2], td[3], 0.5 * (pd[4] + pd[5])]), values)
    np.testing.assert_allclose(mid, 0.5 * (values[2, 3, 4] + values[2, 3, 5]), rtol=1e-12)
    wrap = lighting.brdf_lookup(np.array([th[2], td[3], 0.0]), values)
    np.testing.assert_allclose(wrap, 0.5 * (values[2, 3, 7] + values[2, 3, 0]), rtol=1e-12)
    # clamped beyond the first / last centre in theta_h and theta_d
    edge = lighting.brdf_lookup(np.array([[0.0, td[1], pd[1]], [np.pi / 2, np.pi / 2, pd[1]]]),
                                values)
    np.testing.assert_allclose(edge, values[[0, 5], [1, 6], [1, 1]], rtol=1e-12)


def test_lookup_is_continuous():
    """Small steps of the angles make small steps of f (so float32 GL and float64 NumPy,
    which land on either side of bin boundaries, stay close)."""
    rng = np.random.default_rng(5)
    values = rng.uniform(0, 1, (9, 9, 18, 3))
    a = np.stack([rng.uniform(0, np.pi / 2, 5000), rng.uniform(0, np.pi / 2, 5000),
                  rng.uniform(0, np.pi, 5000)], -1)
    step = 1e-7 * rng.normal(size=a.shape)
    jump = np.abs(lighting.brdf_lookup(a + step, values) - lighting.brdf_lookup(a, values))
    assert jump.max() < 1e-7 * 18 * 4 * 3           # |step| x bins per radian x |dvalue|


def test_tabulated_term_equals_pi_f_cos_of_a_smooth_source():
    """pi f cos of a table built from Cook-Torrance (m = 0.5) at 90 x 90 x 180 bins is within
    1 % of the analytic term, off grazing angles (the interpolation error: measured 0.66 %,
    largest at the kinks of the V-cavity G's min())."""
    def f(wi, wo):
        return models.cook_torrance(wi, wo, kd=0.4, ks=0.6, m=0.5)

    table = table_from_function(f, name="ct")
    rng = np.random.default_rng(6)
    N, L, V = random_pairs(rng, 20000)
    ok = (np.sum(N * L, 1) > 0.2) & (np.sum(N * V, 1) > 0.2)
    got = lighting.tabulated_brdf(N, L, V, table.values)
    want = models.shading_term("cook-torrance", L, V, normal=N, kd=0.4, ks=0.6, m=0.5)
    assert got.shape == (20000, 3)
    np.testing.assert_allclose(got[ok, 0], want[ok], rtol=1e-2, atol=1e-6)
    assert np.all(got[np.sum(N * L, 1) <= 0] == 0.0)
    # a negative control: the same check fails for a table of another roughness
    other = table_from_function(lambda wi, wo: models.cook_torrance(wi, wo, kd=0.4, ks=0.6,
                                                                    m=0.45), (30, 30, 60))
    wrong = lighting.tabulated_brdf(N, L, V, other.values)[ok, 0]
    assert (np.abs(wrong - want[ok]) / want[ok]).max() > 0.05


def table_albedo(table, theta_i, n=48):
    """Directional albedo int f cos dwo of a table through the renderer's own lookup
    (midpoint rule in theta_o, phi_o), for wi at theta_i."""
    t = (np.arange(n) + 0.5) * (np.pi / 2 / n)
    p = (np.arange(2 * n) + 0.5) * (np.pi / n)
    tt, pp = np.meshgrid(t, p, indexing="ij")
    wo = np.stack([np.sin(tt) * np.cos(pp), np.sin(tt) * np.sin(pp), np.cos(tt)], -1)
    wi = np.array([np.sin(theta_i), 0.0, np.cos(theta_i)])
    f = lighting.brdf_lookup(lighting.rusinkiewicz(np.array([0, 0, 1.0]), wi, wo), table.values)
    dw = np.sin(tt) * (np.pi / 2 / n) * (np.pi / n)
    return np.sum(f * (np.cos(tt) * dw)[..., None], axis=(0, 1))


def test_white_furnace_of_tables():
    """Tabulated BRDFs as the renderers read them keep albedo <= 1: a Cook-Torrance table
    (F = 1, the tightest case) and Lambert (exactly kd); the bake of a simulated lossless
    surface is energy bounded (<= 1 + interpolation; measured 0.91 .. 0.998; the raw series,
    unbounded, reaches 1.29 at 85 deg)."""
    from glshade.brdf import gonio, micro
    ct = table_from_function(lambda wi, wo: models.cook_torrance(wi, wo, m=0.4, fresnel="none"),
                             (45, 45, 90))
    lam = table_from_function(lambda wi, wo: models.lambert(wi, wo, kd=0.8), (8, 8, 16))
    sim = gonio.simulate(micro.VGrooves(0.5, "multi"), L=6, rays=40_000, seed=2).to_brdf_table()
    for theta in np.radians([0, 30, 60, 80, 85]):
        assert table_albedo(ct, theta).max() <= 1.0 + 5e-3
        np.testing.assert_allclose(table_albedo(lam, theta), 0.8, rtol=2e-3)
        assert 0.9 < table_albedo(sim, theta).max() <= 1.0 + 5e-3
    assert table_albedo(ct, 0.3).min() > 0.8          # not trivially small

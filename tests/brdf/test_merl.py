"""MERL .binary: layout, round trip, lookup error and clear errors on bad files."""
import math
import os

import numpy as np
import pytest

from glshade.brdf import analytic as A
from glshade.brdf import merl as M


def lam(wi, wo):
    return A.lambert(wi, wo, 0.8)


def blinn(wi, wo):
    return A.blinn(wi, wo, kd=0.2, ks=0.8, ns=32)


def ct(wi, wo):
    return A.cook_torrance(wi, wo, kd=0.2, ks=0.8, m=0.3)


def rgb(wi, wo):
    return np.stack([lam(wi, wo), blinn(wi, wo), ct(wi, wo)], axis=-1)


@pytest.fixture(scope="module")
def tables():
    out = {name: M.tabulate(f) for name, f in (("lambert", lam), ("blinn", blinn), ("ct", ct))}
    # channel c of a table holds v / scale_c, so the RGB table is channel-wise assembly
    out["rgb"] = M.MerlBRDF(np.stack([out["lambert"].raw[0], out["blinn"].raw[1],
                                      out["ct"].raw[2]]))
    return out


def directions(n, max_deg, seed):
    rng = np.random.default_rng(seed)
    u = rng.random((2, n))
    c = 1 - u[0] * (1 - math.cos(math.radians(max_deg)))
    p = 2 * math.pi * u[1]
    s = np.sqrt(1 - c * c)
    return np.stack([s * np.cos(p), s * np.sin(p), c], -1)


def test_layout_and_scales(tmp_path, tables):
    p = M.write_merl(tmp_path / "rgb.binary", tables["rgb"])
    blob = open(p, "rb").read()
    assert len(blob) == 34_992_012 == M.FILE_BYTES
    assert np.array_equal(np.frombuffer(blob[:12], "<i4"), [90, 90, 180])
    vals = np.frombuffer(blob[12:], "<f8")
    # bin (th, td, pd) = (10, 20, 30) of the green channel, by the documented flat index
    ith, itd, ipd = 10, 20, 30
    raw = vals[1 * 1_458_000 + ipd + 180 * itd + 16200 * ith]
    th, td, pd = M.bin_centres()
    wi, wo = M.from_half_diff(th[ith], td[itd], pd[ipd])
    assert math.isclose(raw * 1.15 / 1500, float(blinn(wi, wo)), rel_tol=1e-12)
    # red channel is the Lambertian 0.8/pi everywhere it has data
    red = vals[:1_458_000]
    assert np.allclose(red[red >= 0] / 1500, 0.8 / math.pi, rtol=1e-14)
    assert np.count_nonzero(red < 0) > 0        # "no data" below the horizon


def test_round_trip_exact(tmp_path, tables):
    p = M.write_merl(tmp_path / "a.binary", tables["ct"])
    r = M.read_merl(p)
    assert np.array_equal(r.raw, tables["ct"].raw) and r.path == os.fspath(p)
    q = M.write_merl(tmp_path / "b.binary", r)
    assert open(p, "rb").read() == open(q, "rb").read()
    # from physical values: raw = v / scale, read back within one ulp-level rounding
    v = tables["ct"].values
    r2 = M.read_merl(M.write_merl(tmp_path / "c.binary", v))
    np.testing.assert_allclose(r2.values, v, rtol=4e-16, atol=0)


def test_half_diff_inverse():
    rng = np.random.default_rng(1)
    th, td = rng.uniform(0, 1.5, (2, 2000))
    pd = rng.uniform(-math.pi, math.pi, 2000)
    ph = rng.uniform(-math.pi, math.pi, 2000)
    wi, wo = M.from_half_diff(th, td, pd, ph)
    a, b, c, d = M.half_diff(wi, wo)
    for x, y in ((a, th), (b, ph), (c, td), (d, pd)):
        assert np.max(np.abs(x - y)) < 1e-9


def test_lookup_is_nearest_bin_centre(tables):
    """evaluate() returns f at the centre of the bin the pair falls in, where the bin is
    computed independently (angles from dot products, edges by searchsorted)."""
    wi, wo = directions(20_000, 80, 2), directions(20_000, 80, 3)
    h = wi + wo
    h /= np.linalg.norm(h, axis=1, keepdims=True)
    th = np.arccos(h[:, 2])
    td = np.arccos(np.clip(np.sum(wi * h, 1), -1, 1))
    # phi_d: angle of wi's component orthogonal to h, measured from the "toward +z-tilt" axis
    ex = np.stack([h[:, 0] * h[:, 2], h[:, 1] * h[:, 2], -(1 - h[:, 2] ** 2)], 1)
    ex /= np.linalg.norm(ex, axis=1, keepdims=True) + 1e-300
    ex = -ex  # rotated x axis: (cos th cos ph, cos th sin ph, -sin th)
    ey = np.cross(h, ex)
    pd = np.arctan2(np.sum(wi * ey, 1), np.sum(wi * ex, 1)) % math.pi
    eh, ed, ep = M.bin_edges()
    i = np.clip(np.searchsorted(eh, th, "right") - 1, 0, 89)
    j = np.clip(np.searchsorted(ed, td, "right") - 1, 0, 89)
    k = np.clip(np.searchsorted(ep, pd, "right") - 1, 0, 179)
    ch, cd, cp = M.bin_centres()
    ci, co = M.from_half_diff(ch[i], cd[j], cp[k])
    got = M.evaluate(tables["rgb"], wi, wo)
    want = rgb(ci, co)
    # pairs within 1e-9 of a bin edge may round either way: exclude them
    def near(x, e):
        return np.min(np.abs(x[:, None] - e[None, :]), axis=1) < 1e-9
    ok = ~(near(th, eh) | near(td, ed) | near(pd, ep))
    assert ok.mean() > 0.99
    np.testing.assert_allclose(got[ok], want[ok], rtol=1e-12, atol=0)
    # the same with a table whose raw value is its own flat index: catches folds of phi_d
    # that are equivalent for mirror-symmetric BRDFs (|phi_d| instead of phi_d + pi)
    idx_table = M.MerlBRDF(np.broadcast_to(np.arange(M.N_BINS, dtype=float).reshape(M.DIMS),
                                           (3,) + M.DIMS))
    flat = np.rint(M.evaluate(idx_table, wi, wo)[:, 0] / M.SCALE[0]).astype(np.int64)
    assert np.array_equal(flat[ok], (k + 180 * j + 16200 * i)[ok])


def test_lambert_lookup_exact(tables):
    wi, wo = directions(50_000, 75, 4), directions(50_000, 75, 5)
    np.testing.assert_array_equal(M.evaluate(tables["lambert"], wi, wo)[:, 0],
                                  np.full(50_000, 0.8 / math.pi))


@pytest.mark.parametrize("name", ["blinn", "ct"])
def test_lookup_error_within_bin_variation(tables, name):
    """Nearest-neighbour error <= the variation of f over the bin (27 points of the bin)."""
    f = {"blinn": blinn, "ct": ct}[name]
    wi, wo = directions(4_000, 75, 6), directions(4_000, 75, 7)
    var = M.bin_variation(f, wi, wo)
    err = np.abs(M.evaluate(tables[name], wi, wo)[:, 0] - f(wi, wo))
    assert np.all(err <= var * (1 + 1e-9) + 1e-12)
    rel = err / f(wi, wo)
    bound = {"blinn": 0.08, "ct": 0.15}[name]       # measured 0.07 / 0.12 (theta <= 75 deg)
    assert rel.max() < bound and rel.max() > 1e-3


def _albedo_analytic(f, theta_i, n_theta=32, n_phi=64):
    t = (np.arange(n_theta) + 0.5) * (0.5 * math.pi / n_theta)
    p = (np.arange(n_phi) + 0.5) * (2 * math.pi / n_phi)
    tt, pp = np.meshgrid(t, p, indexing="ij")
    wo = np.stack([np.sin(tt) * np.cos(pp), np.sin(tt) * np.sin(pp), np.cos(tt)], -1)
    wi = np.array([math.sin(theta_i), 0.0, math.cos(theta_i)])
    dw = np.sin(tt) * (0.5 * math.pi / n_theta) * (2 * math.pi / n_phi)
    return float(np.sum(f(wi, wo) * np.cos(tt) * dw))


def test_white_furnace_tables(tables):
    """Tabulated albedo <= 1 for the energy-conserving sources (Lambert 0.8, Cook-Torrance
    with F = 1 and V-cavity G) and within 3 % of the source's own albedo for all three
    (normalised Blinn-Phong's (ns+8)/(8 pi) overshoots 1 near normal incidence by itself)."""
    for name, f in (("lambert", lam), ("blinn", blinn), ("ct", ct)):
        for t in (0.0, 0.5, 1.0, 1.3):
            a = M.directional_albedo(tables[name], t, 32, 64)
            src = _albedo_analytic(f, t)
            np.testing.assert_allclose(a, src, rtol=0.03)
            if name != "blinn":
                assert np.all(a <= 1.0), (name, t, a)
    a = M.directional_albedo(tables["lambert"], 0.3, 64, 128)
    np.testing.assert_allclose(a, 0.8, rtol=2e-3)


def test_zero_below_horizon_and_no_data(tables):
    wi = np.array([0.0, 0.0, 1.0])
    assert np.all(M.evaluate(tables["ct"], wi, np.array([0.6, 0.0, -0.8])) == 0)
    raw = tables["lambert"].raw.copy()
    raw[:, 0] = -1.0
    t = M.MerlBRDF(raw)
    assert np.all(M.evaluate(t, wi, wi) == 0)       # theta_h = 0 bin has no data


@pytest.fixture(scope="module")
def good_blob(tmp_path_factory):
    p = tmp_path_factory.mktemp("merl") / "good.binary"
    M.write_merl(p, M.MerlBRDF(np.full((3, 90, 90, 180), 1500.0)))
    assert M.read_merl(p).values[0, 0, 0, 0] == 1.0
    return p.read_bytes()


@pytest.mark.parametrize("case", ["empty", "header-only", "truncated", "trailing", "dims",
                                  "nan"])
def test_bad_files_give_clear_value_error(tmp_path, good_blob, case):
    blob = good_blob
    if case == "empty":
        blob = b""
    elif case == "header-only":
        blob = blob[:12]
    elif case == "truncated":
        blob = blob[: len(blob) - 8]
    elif case == "trailing":
        blob = blob + b"\0"
    elif case == "dims":
        blob = np.array([180, 90, 90], "<i4").tobytes() + blob[12:]
    elif case == "nan":
        blob = blob[: 12 + 8 * 1000] + np.array([np.nan]).tobytes() + blob[12 + 8 * 1001:]
    p = tmp_path / f"bad-{case}.binary"
    p.write_bytes(blob)
    with pytest.raises(ValueError, match=f"bad-{case}.binary") as info:
        M.read_merl(p)
    assert "MERL" in str(info.value)

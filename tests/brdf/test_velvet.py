"""Velvet (vertical fibres on a dark base) in the virtual gonioreflectometer: the geometry is
traced exactly, energy is conserved, the simulation is reciprocal, and the velvet signature
(back-scatter toward the light, brightening toward grazing angles) is there, measured against
a Lambertian of the same albedo -- with the Lambertian plane as the negative control."""
import numpy as np
import pytest

from glshade.brdf import gonio as G
from glshade.brdf import micro, sh
from glshade.brdf.command import main
from glshade.brdf.velvet import Velvet


def _incident(theta_deg, n):
    t = np.radians(theta_deg)
    return np.tile([np.sin(t), 0.0, np.cos(t)], (n, 1))


def cone_ratio(geo, theta_i, cone, n=60_000, seed=0):
    """f averaged over an exit cone, divided by the Lambertian of the same directional albedo
    (rho(theta_i)/pi).  cone = (theta_o_lo, theta_o_hi, phi_o centre or None, width deg)."""
    rng = np.random.default_rng(seed)
    wo, w, _ = geo.trace(_incident(theta_i, n), rng)
    t0, t1, pc, width = cone
    tho = np.degrees(np.arccos(np.clip(wo[:, 2], -1, 1)))
    sel = (tho >= t0) & (tho < t1)
    span = 2 * np.pi
    if pc is not None:
        ph = np.degrees(np.arctan2(wo[:, 1], wo[:, 0]))
        sel &= np.abs((ph - pc + 180) % 360 - 180) < width / 2
        span = np.radians(width)
    proj = span * 0.5 * (np.sin(np.radians(t1)) ** 2 - np.sin(np.radians(t0)) ** 2)
    return float((w * sel).sum() / n / proj / (w.mean() / np.pi))


RETRO = (67.5, 82.5, 0.0, 30.0)      # around wo = wi for theta_i = 75
MIRROR = (67.5, 82.5, 180.0, 30.0)   # around the mirror direction


@pytest.mark.parametrize("geo, velvet", [(Velvet(), True), (micro.LambertPlane(0.5), False)],
                         ids=["velvet", "lambert-control"])
def test_backscatter_signature(geo, velvet):
    """Velvet sends light back toward a grazing light (the lit fibre sides face it): f near
    wo = wi is > 2x the Lambertian of its albedo and > 2.5x the mirror direction's.  A
    Lambertian plane gives 1 and 1 (so the criterion can fail)."""
    retro = cone_ratio(geo, 75.0, RETRO)
    mirror = cone_ratio(geo, 75.0, MIRROR, seed=1)
    assert (retro > 2.0 and retro > 2.5 * mirror) == velvet
    if not velvet:
        assert abs(retro - 1) < 0.1 and abs(mirror - 1) < 0.1


def test_grazing_brightening():
    """Looking straight down one sees the dark base between the fibres; at grazing incidence
    the light meets the bright fibre sides: the directional albedo rises > 3x from 0 to 80 deg
    (a Lambertian's is flat).  Reciprocity turns this into rim brightening on a lit object."""
    rng = np.random.default_rng(2)
    a0 = Velvet().trace(_incident(0.0, 40_000), rng)[1].mean()
    a80 = Velvet().trace(_incident(80.0, 40_000), rng)[1].mean()
    assert a80 > 3.0 * a0
    l0 = micro.LambertPlane(0.5).trace(_incident(0.0, 1000), rng)[1].mean()
    l80 = micro.LambertPlane(0.5).trace(_incident(80.0, 1000), rng)[1].mean()
    assert l0 == l80


@pytest.fixture(scope="module")
def velvet_l6():
    return G.simulate(Velvet(), L=6, rays=60_000, seed=4)


def test_matrix_carries_the_signature(velvet_l6):
    """What the renderers get (the band-limited SH BRDF) keeps the signature: at
    theta_i = theta_o = 70 deg, f(retro) > 1.5 rho/pi > f(forward), and f at grazing view
    for normal light exceeds f straight back up (the rim)."""
    r = velvet_l6
    rho = r.albedo
    t = np.radians(70.0)
    wi = np.array([np.sin(t), 0.0, np.cos(t)])
    retro = r.evaluate(wi, wi)
    forward = r.evaluate(wi, wi * [-1, 1, 1])
    assert retro > 1.5 * rho / np.pi > forward
    z = np.array([0.0, 0.0, 1.0])
    assert r.evaluate(wi, z) < r.evaluate(wi, wi)


def test_reciprocity_exact_and_albedo_below_one(velvet_l6):
    r = velvet_l6
    off = sh.iso_offsets(r.L)
    for m in range(r.L + 1):
        n = r.L + 1 - m
        b = r.C[off[m]:off[m + 1]].reshape(n, n)
        assert np.array_equal(b, b.T)
    assert 0.0 < r.albedo < 1.0
    a = r.directional_albedo(np.linspace(0.2, 1.0, 9))
    assert np.all(a < 1.0)


def test_reciprocal_before_symmetrisation():
    r = G.simulate(Velvet(), L=4, rays=40_000, seed=3, symmetrise=False)
    C, se = r.full(), sh.iso_to_full(r.se, 4)
    bound = se + se.T
    off = ~np.eye(len(C), dtype=bool) & (bound > 0)
    assert np.max(np.abs((C - C.T)[off]) / bound[off]) < 5.0
    assert np.max(np.abs(C - C.T)) > 0.0


def test_white_furnace():
    """Lossless fibres and base: every ray escapes with w = 1 (up to the few still inside
    after max_bounces, counted as lost).  Absorbing velvet: albedo <= 1 everywhere."""
    c, alb, se = G.white_furnace(Velvet(fibre_albedo=1.0, base_albedo=1.0), 4_000, 4, seed=1)
    assert np.all(alb <= 1.0) and np.all(alb > 0.998)
    c, alb, se = G.white_furnace(Velvet(), 4_000, 4, seed=1)
    assert np.all(alb < 1.0) and np.all(np.diff(alb) < 0)     # cos bins: grazing first


def test_geometry_is_traced_exactly():
    """First events of rays from the top plane: a fibre-side hit lies on the fibre's circle
    (the ray-cylinder root), inside its cell, below the top."""
    v = Velvet(radius=0.3, height=2.0)
    rng = np.random.default_rng(5)
    n = 5000
    p = np.concatenate([50 * rng.random((n, 2)), np.full((n, 1), 2.0)], 1)
    wi = micro.sample_cosine(n, rng)
    d = -wi
    ci, cj = np.floor(p[:, 0]).astype(np.int64), np.floor(p[:, 1]).astype(np.int64)
    key = np.uint64(99)
    t, kind, cx, cy = v.next_event(p, d, ci, cj, key)
    q = p + t[:, None] * d
    outside = np.hypot(p[:, 0] - cx, p[:, 1] - cy) > 0.3      # not on a fibre's top disc
    side = (kind == 0) & outside
    assert side.sum() > 100
    np.testing.assert_allclose(np.hypot(q[side, 0] - cx[side], q[side, 1] - cy[side]), 0.3,
                               atol=1e-9)
    assert np.all((q[side, 2] >= 0) & (q[side, 2] <= 2.0))
    assert np.all((np.floor(q[side, 0]) == ci[side]) & (np.floor(q[side, 1]) == cj[side]))
    cx2, cy2 = v.fibre_centres(ci, cj, key)
    assert np.array_equal(cx, cx2) and np.array_equal(cy, cy2)     # deterministic layout
    assert np.all(np.abs(cx - ci - 0.5) <= 0.2 + 1e-12)            # fibres stay in their cell


def test_exit_directions_and_reproducibility():
    rng = np.random.default_rng(0)
    wo, w, nb = Velvet().trace(micro.sample_cosine(20_000, rng), rng)
    live = w > 0
    assert np.all(wo[live, 2] > 0.0) and np.all(nb[live] >= 1)
    np.testing.assert_allclose(np.linalg.norm(wo[live], axis=1), 1.0, atol=1e-12)
    a = G.simulate(Velvet(), L=3, rays=4_000, seed=7, batches=4, chunk=1_000)
    b = G.simulate(Velvet(), L=3, rays=4_000, seed=7, batches=4, chunk=1_000)
    c = G.simulate(Velvet(), L=3, rays=4_000, seed=8, batches=4, chunk=1_000)
    assert np.array_equal(a.C, b.C) and not np.array_equal(a.C, c.C)


@pytest.mark.parametrize("kw, field", [({"radius": 0.5}, "radius"), ({"height": 0}, "height"),
                                       ({"fibre_albedo": 1.2}, "fibre_albedo"),
                                       ({"base_albedo": -0.1}, "base_albedo")])
def test_bad_parameters_name_the_field(kw, field):
    with pytest.raises(ValueError, match=field):
        Velvet(**kw)


def test_cli_simulates_velvet(tmp_path, capsys):
    out = tmp_path / "v.npz"
    assert main(["simulate", "velvet", "--param", "radius=0.2", "--order", "4", "--rays",
                 "6000", "--quiet", "-o", str(out)]) == 0
    assert "velvet L=4 rays=6000" in capsys.readouterr().out
    r = G.GonioResult.load(out)
    assert r.geometry == "velvet" and r.params["radius"] == 0.2 and r.isotropic
    assert main(["plot", str(out), "-o", str(tmp_path / "v.png")]) == 0
    assert (tmp_path / "v.png").stat().st_size > 10_000

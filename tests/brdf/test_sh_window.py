"""Band-limiting window and energy bound of the SH bakes (glshade.brdf.sheval): brushed metal
at L = 12 rings (black and white bands on a sphere) unless the bake damps the high bands; the
raw series stays what the checks against closed forms evaluate."""
import numpy as np
import pytest

from glshade.brdf import gonio, micro, sh
from glshade.brdf import sheval as S
from glshade.model.brdf_aniso import node_directions


@pytest.fixture(scope="module")
def brushed():
    """The documented brushed metal (docs/explanation/brdf.md), L = 12 (fewer rays: the
    ringing is truncation, not noise)."""
    return gonio.simulate(micro.BrushedMetal(depth=0.25), L=12, rays=60_000, seed=0)


def node_kernel(result, window):
    """K_L at the anisotropic table's nodes above cos 0.05, both directions: (M, M)."""
    w = node_directions(16).reshape(-1, 3)
    w = w[w[:, 2] > 0.05]
    Y = sh.sh_eval(w, result.L)
    return Y @ S.windowed(result.full(), result.L, window) @ Y.T


def test_band_window_factors():
    assert np.array_equal(S.band_window(4, "none"), np.ones(5))
    for kind in ("lanczos", "hann"):
        w = S.band_window(12, kind)
        assert w[0] == 1.0 and np.all(np.diff(w) < 0) and 0 < w[-1] < 0.2
    assert S.band_window(12, "hann")[6] < S.band_window(12, "lanczos")[6]
    with pytest.raises(ValueError, match="window: 'box' is not one of lanczos, hann, none"):
        S.band_window(4, "box")


def test_window_bounds_the_ringing_of_brushed_metal(brushed):
    """Most negative K / peak K and the negative mass: raw -0.21 and 0.33, Lanczos -0.021
    and 0.019, Hann -0.016 and 0.017 (measured at 200k rays; here 60k)."""
    ratios = {}
    for window in ("none", "lanczos", "hann"):
        K = node_kernel(brushed, window)
        ratios[window] = (K.min() / K.max(), -K[K < 0].sum() / K[K > 0].sum())
    assert ratios["none"][0] < -0.15 and ratios["none"][1] > 0.2      # the zebra stripes
    assert ratios["hann"][0] > -0.03 and ratios["hann"][1] < 0.03
    assert ratios["lanczos"][0] > -0.04 and ratios["lanczos"][1] < 0.04
    assert S.BAKE_WINDOW == "lanczos"


def furnace(f, dirs, n=64):
    """Directional albedo int f(w, wo) cos dwo for each of dirs (M, 3): Gauss-Legendre."""
    z, wz = sh.gauss_legendre(n, 0.0, 1.0)
    t, p = np.meshgrid(np.arccos(z), (np.arange(2 * n) + 0.5) * (np.pi / n), indexing="ij")
    q = S.direction(t, p).reshape(-1, 3)
    weight = np.repeat(wz, 2 * n) * (np.pi / n) * q[:, 2]
    return np.array([(f(d[None, :], q) * weight).sum() for d in dirs])


def test_bake_keeps_white_furnace_albedo_at_most_1(brushed):
    theta = np.radians([0, 30, 60, 75, 85, 88])
    dirs = np.concatenate([S.direction(theta, 0 * theta), S.direction(theta, 0 * theta + 1.6)])
    C, L = brushed.full(), brushed.L
    baked = furnace(S.baked_function(C, L, False), dirs)
    assert baked.max() <= 1.0 + 2e-3 and baked.min() > 0.8
    raw = furnace(lambda wi, wo: S.evaluate_matrix(C, L, wi, wo), dirs)
    assert raw.max() > 2.0                                   # clamped ringing adds energy
    unbounded = furnace(S.baked_function(C, L, False, max_albedo=None), dirs)
    assert 1.05 < unbounded.max() < raw.max()                # grazing: the bound is needed


def test_tables_are_the_baked_function(brushed):
    """The anisotropic table (what GL and the reference both read) holds baked_function at
    its nodes; the raw bake (window "none", no bound) is the old formula."""
    n = 8
    w = node_directions(n).reshape(-1, 3)
    f = S.baked_function(brushed.full(), brushed.L, False)
    table = brushed.anisotropic_table(n).values[..., 0].reshape(n * n, n * n)
    np.testing.assert_allclose(table, f(w[:, None], w[None, :]), rtol=2e-6, atol=1e-7)
    raw = S.anisotropic_table(brushed, n, window="none", max_albedo=None).values[..., 0]
    np.testing.assert_allclose(raw.reshape(n * n, n * n),
                               brushed.evaluate(w[:, None], w[None, :]), rtol=2e-6, atol=1e-7)
    assert brushed.anisotropic_table(n) is brushed.anisotropic_table(n)          # cached
    assert brushed.anisotropic_table(n, "none") is not brushed.anisotropic_table(n)
    iso = gonio.simulate(micro.VGrooves(0.5), L=4, rays=8_000, seed=1)
    assert iso.to_brdf_table() is iso.to_brdf_table()
    assert not np.array_equal(iso.to_brdf_table().values, iso.to_brdf_table("none").values)


def documented_example():
    """The brushed-metal Python block of docs/explanation/brdf.md (the one that calls
    BrushedMetal)."""
    from pathlib import Path
    text = (Path(__file__).resolve().parents[2] / "docs" / "explanation" / "brdf.md").read_text(
        encoding="utf-8")
    blocks = [b.split("```", 1)[0] for b in text.split("```python\n")[1:]]
    (block,) = [b for b in blocks if "micro.BrushedMetal(depth=0.25)" in b]
    return block


def bright_runs(image, floor=0.05):
    """Separate bright bands along the vertical centre line (across the streak): runs of rows
    brighter than ``floor`` (2.5x the ambient-only 0.02 of the unlit metal)."""
    col = image[:, image.shape[1] // 2 - 4: image.shape[1] // 2 + 4].mean(axis=1)
    return int(np.count_nonzero(np.diff((col > floor).astype(int)) == 1))


def test_documented_brushed_metal_example_has_no_zebra_stripes(tmp_path, monkeypatch):
    """The documented example runs as written (fewer rays), writes its PNG, and its highlight is
    one streak: the raw series (window="none") draws bright and dark bands about it."""
    import dataclasses

    import glshade as gs
    monkeypatch.chdir(tmp_path)
    code = documented_example().replace("rays=200_000", "rays=40_000")
    ns = {}
    exec(compile(code, "docs/explanation/brdf.md", "exec"), ns)
    assert (tmp_path / "brushed-metal.png").stat().st_size > 5_000
    frame, scene = ns["frame"], ns["scene"]
    assert np.isfinite(frame.color).all() and frame.color.max() > 1.0
    raw_mat = gs.Material(ambient=0.08, brdf=ns["brushed"].anisotropic_table(window="none"))
    mesh = dataclasses.replace(scene.meshes[0], material=raw_mat)
    raw = gs.render(scene.replace(meshes=[mesh]), "phong", size=(256, 256))
    grey = lambda f: f.color.mean(axis=-1) * f.mask
    assert bright_runs(grey(frame)) == 1                    # one streak
    assert bright_runs(grey(raw)) >= 4                      # zebra: measured 7

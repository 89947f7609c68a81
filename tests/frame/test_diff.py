"""glshade.diff / assert_close on synthetic images (no GL)."""
import numpy as np
import pytest
from PIL import Image

import glshade as gs

H, W = 40, 48


def levels(value=100, h=H, w=W):
    return np.full((h, w, 3), value, np.uint8)


def disk(radius=12.0, centre=(20, 24), h=H, w=W):
    r, c = np.mgrid[0:h, 0:w]
    return (r - centre[0]) ** 2 + (c - centre[1]) ** 2 <= radius ** 2


def silhouette_by_hand(mask):
    """Covered pixels with at least one uncovered 8-neighbour (outside the image = covered)."""
    h, w = mask.shape
    out = np.zeros_like(mask)
    for r in range(h):
        for c in range(w):
            if not mask[r, c]:
                continue
            for dr in (-1, 0, 1):
                for dc in (-1, 0, 1):
                    rr, cc = r + dr, c + dc
                    if 0 <= rr < h and 0 <= cc < w and not mask[rr, cc]:
                        out[r, c] = True
    return out


def frame(color, mask):
    return gs.Frame(color=np.asarray(color, np.float32), mask=np.asarray(mask, bool))


# --------------------------------------------------------------------------- counts

def test_identical_images():
    rep = gs.diff(levels(), levels())
    assert rep.size == (W, H)
    assert rep.interior.pixels == H * W and rep.interior.at_0 == H * W
    assert rep.interior.max == 0 and rep.interior.mean == 0.0
    assert rep.silhouette.pixels == 0
    assert rep.coverage_mismatches == rep.only_in_a == rep.only_in_b == 0
    assert not rep.error.any()
    assert rep.failures() == []


def test_counts_at_0_1_and_2_or_more_levels_exact():
    a, b = levels(), levels()
    one = [(3, 4), (10, 11), (20, 30)]
    two = [(5, 5), (6, 7)]
    big = (30, 40)
    for r, c in one:
        a[r, c, 0] += 1                     # +1 on one channel
    a[20, 31] = (99, 101, 100)              # -1 and +1: pixel error is the max, 1
    for r, c in two:
        a[r, c, 2] -= 2
    a[big + (1,)] = 200                     # 100 levels
    rep = gs.diff(a, b)
    n = H * W
    assert rep.interior.at_1 == 4 and rep.interior.at_2_or_more == 3
    assert rep.interior.at_0 == n - 7
    assert rep.interior.max == 100
    assert rep.interior.mean == pytest.approx((4 * 1 + 2 * 2 + 100) / n, rel=1e-12)
    assert rep.error[20, 31] == 1 and rep.error[5, 5] == 2 and rep.error[big] == 100
    assert int(rep.error.sum()) == 4 + 4 + 100
    assert rep.fraction_interior_at_1 == pytest.approx(4 / n)


def test_float_images_are_quantised_first():
    base = np.float32(100 / 255)              # exactly level 100
    b = np.full((H, W, 3), base, np.float32)
    a = b.copy()
    a[2, 2, 0] = 100.3 / 255                  # same 8-bit level: no error
    a[3, 3, 0] = 101 / 255                    # one level
    a[4, 4, 0] = 3.0                          # clamped to 1.0: 255 - 100 levels
    rep = gs.diff(a, b, srgb=False)    # linear levels
    assert rep.error[2, 2] == 0 and rep.error[3, 3] == 1 and rep.error[4, 4] == 155
    assert rep.interior.at_1 == 1 and rep.interior.at_2_or_more == 1
    assert rep.float_max_interior == pytest.approx(3.0 - float(base), abs=1e-6)


# --------------------------------------------------------------------------- regions

def test_interior_silhouette_split_on_a_disk():
    m = disk()
    sil = silhouette_by_hand(m)
    inner = m & ~sil
    assert sil.sum() > 0 and inner.sum() > 0
    a, b = levels(), levels()
    a[20, 24, 0] += 1            # centre: interior, 1 level
    sr, sc = np.argwhere(sil)[0]
    a[sr, sc, 1] += 3            # silhouette, 3 levels
    a[0, 0, 2] += 50             # outside the disk: not counted anywhere
    rep = gs.diff(a, b, mask_a=m, mask_b=m)
    assert rep.interior.pixels == inner.sum()
    assert rep.silhouette.pixels == sil.sum()
    assert rep.interior.pixels + rep.silhouette.pixels == m.sum()
    assert rep.interior.max == 1 and rep.interior.at_1 == 1
    assert rep.silhouette.max == 3 and rep.silhouette.at_2_or_more == 1
    assert rep.error[0, 0] == 0
    assert rep.worst["row"] == sr and rep.worst["col"] == sc and rep.worst["levels"] == 3
    assert rep.coverage_mismatches == 0


def test_frames_use_their_masks():
    m = disk()
    color = np.full((H, W, 3), 0.25, np.float32)
    other = color.copy()
    other[~m] = 0.9                          # background differs: ignored
    rep = gs.diff(frame(color, m), frame(other, m))
    assert rep.interior.max == 0 and rep.silhouette.max == 0
    assert rep.interior.pixels + rep.silhouette.pixels == m.sum()
    assert rep.silhouette.pixels == silhouette_by_hand(m).sum()


def test_coverage_mismatches_only_in_a_and_b():
    ma = disk(centre=(20, 24))
    mb = disk(centre=(20, 26))               # shifted two columns right
    rep = gs.diff(levels(), levels(), mask_a=ma, mask_b=mb)
    assert rep.only_in_a == (ma & ~mb).sum() > 0
    assert rep.only_in_b == (mb & ~ma).sum() > 0
    assert rep.coverage_mismatches == (ma ^ mb).sum() == rep.only_in_a + rep.only_in_b
    np.testing.assert_array_equal(rep.mismatch, ma ^ mb)
    both = ma & mb
    assert rep.interior.pixels + rep.silhouette.pixels == both.sum()
    # interior must be interior in *both* masks
    expected_interior = both & ~silhouette_by_hand(ma) & ~silhouette_by_hand(mb)
    assert rep.interior.pixels == expected_interior.sum()
    assert rep.failures() == [f"{rep.coverage_mismatches} coverage mismatches > 0"]
    assert rep.failures(max_coverage_mismatches=rep.coverage_mismatches) == []


def test_mismatched_pixels_carry_no_level_error():
    ma = disk()
    mb = ma.copy()
    mb[20, 24] = False                        # a hole in b
    a = levels()
    a[20, 24] = 255
    rep = gs.diff(a, levels(), mask_a=ma, mask_b=mb)
    assert rep.error[20, 24] == 0 and rep.only_in_a == 1 and rep.only_in_b == 0
    # the hole's 8 neighbours are no longer interior
    assert rep.interior.pixels == (ma & ~silhouette_by_hand(ma)).sum() - 9


# --------------------------------------------------------------------------- worst pixel

def test_worst_pixel_location_and_values():
    a, b = levels(), levels()
    a[7, 13] = (100, 104, 100)
    a[31, 2] = (90, 100, 100)                # the worst: 10 levels
    b[31, 2] = (100, 100, 97)
    rep = gs.diff(a, b)
    assert rep.worst == {"row": 31, "col": 2, "levels": 10, "a": [90, 100, 100],
                         "b": [100, 100, 97]}


def test_worst_pixel_is_covered_even_when_nothing_differs():
    m = disk()
    a = levels()
    a[~m] = 7                                 # uncovered background differs
    rep = gs.diff(a, levels(), mask_a=m, mask_b=m)
    assert rep.worst["levels"] == 0
    r, c = rep.worst["row"], rep.worst["col"]
    assert m[r, c], f"worst pixel ({r}, {c}) is not covered by either image"


def test_worst_empty_when_nothing_covered_by_both():
    m = np.zeros((H, W), bool)
    rep = gs.diff(levels(), levels(), mask_a=m, mask_b=m)
    assert rep.worst == {} and rep.interior.pixels == 0 and rep.silhouette.pixels == 0


def test_float_max_interior():
    m = disk()
    sil = silhouette_by_hand(m)
    b = np.full((H, W, 3), 100 / 255, np.float32)   # level 100, far from a rounding edge
    a = b.copy()
    a[20, 24, 1] += np.float32(1e-4)          # interior
    a[20, 25, 2] -= np.float32(3e-5)          # interior
    sr, sc = np.argwhere(sil)[0]
    a[sr, sc, 0] += np.float32(0.3)           # silhouette: excluded from the float max
    rep = gs.diff(frame(a, m), frame(b, m))
    expected = float(np.float64(a[20, 24, 1]) - np.float64(b[20, 24, 1]))
    assert rep.float_max_interior == pytest.approx(expected, rel=1e-6)
    assert "interior float max" in str(rep)
    sil_failure = f"silhouette max {rep.silhouette.max} > 1 levels"
    assert rep.failures(max_float_error=2e-5) == [
        sil_failure, f"interior float error {expected:.3g} > {2e-5:.3g}"]
    assert rep.failures(max_float_error=2e-4) == [sil_failure]
    assert rep.failures() == [sil_failure]    # no float check unless asked


def test_float_max_is_none_for_uint8_input():
    assert gs.diff(levels(), levels()).float_max_interior is None


# --------------------------------------------------------------------------- heat map

def test_heatmap_png(tmp_path):
    ma = disk(centre=(20, 24))
    mb = disk(centre=(20, 25))
    a, b = levels(), levels()
    a[20, 24, 0] += 9                         # the max error: white
    a[18, 22, 1] += 3                         # a third of the max: red
    rep = gs.diff(a, b, mask_a=ma, mask_b=mb)
    out = rep.heatmap(tmp_path / "heat.png")
    with Image.open(out) as im:
        assert im.format == "PNG" and im.mode == "RGB" and im.size[0] > W and im.size[1] > H
        picture = np.asarray(im)
    px = picture[:H, :W]                      # the map; its colour bar and scale beside it
    assert px[20, 24].tolist() == [255, 255, 255]
    assert px[18, 22].tolist() == [255, 0, 0]
    assert px[20, 20].tolist() == [0, 0, 0]            # covered, no error
    assert px[0, 0].tolist() == [0, 0, 0]              # covered by neither
    only_a = np.argwhere(ma & ~mb)
    only_b = np.argwhere(mb & ~ma)
    assert len(only_a) and len(only_b)
    for r, c in only_a:
        assert px[r, c].tolist() == [0, 255, 255]
    for r, c in only_b:
        assert px[r, c].tolist() == [255, 0, 255]
    # every non-black pixel is an error or a mismatch
    lit = px.any(axis=2)
    np.testing.assert_array_equal(lit, (rep.error > 0) | rep.mismatch)


def test_heatmap_all_black_when_equal(tmp_path):
    out = gs.diff(levels(), levels()).heatmap(tmp_path / "h.png")
    with Image.open(out) as im:
        assert not np.asarray(im)[:H, :W].any()


# --------------------------------------------------------------------------- assert_close

def test_assert_close_passes_within_tolerance():
    big_a, big_b = levels(h=100, w=100), levels(h=100, w=100)
    big_a[50, 50, 1] += 1                     # 1 of 10 000 interior pixels at 1 level: 0.01 %
    rep = gs.assert_close(big_a, big_b)
    assert isinstance(rep, gs.DiffReport) and rep.interior.at_1 == 1
    a, b = levels(), levels()
    a[10, 10, 0] += 1                         # 1 of 1 920: 0.052 % > 0.05 %
    with pytest.raises(AssertionError, match="% of interior pixels"):
        gs.assert_close(a, b)


def test_assert_close_failure_message_explains_itself(tmp_path):
    a, b = levels(), levels()
    a[12, 34] = (100, 103, 100)
    heat = tmp_path / "heat.png"
    with pytest.raises(AssertionError) as info:
        gs.assert_close(a, b, heatmap=heat)
    msg = str(info.value)
    assert "interior max 3 > 1 levels" in msg
    assert "interior" in msg and "silhouette" in msg and "coverage mismatches" in msg
    assert "worst pixel: row 12, col 34: 3 levels" in msg
    assert "[100, 103, 100]" in msg
    assert heat.exists()                      # heat map written on failure
    with Image.open(heat) as im:
        assert im.size[0] > W and im.size[1] > H    # the map, its colour bar and scale


def test_assert_close_no_heatmap_on_success(tmp_path):
    heat = tmp_path / "heat.png"
    gs.assert_close(levels(), levels(), heatmap=heat)
    assert not heat.exists()


def test_assert_close_max_level():
    a, b = levels(), levels()
    a[5, 5, 0] += 2
    with pytest.raises(AssertionError, match="interior max 2 > 1"):
        gs.assert_close(a, b, max_fraction_above_0=1.0)
    gs.assert_close(a, b, max_levels=2, max_fraction_above_0=0.001)


def test_max_fraction_above_0_enforced():
    b = levels(h=100, w=100)                 # 10 000 interior pixels
    a = b.copy()
    for i in range(5):
        a[10 + i, 20, 0] += 1                # 5 / 10 000 = 0.05 %: exactly the default limit
    gs.assert_close(a, b)
    a[60, 60, 2] += 1                        # 6 / 10 000 = 0.06 %: over it
    with pytest.raises(AssertionError) as info:
        gs.assert_close(a, b)
    assert "0.0600 % of interior pixels" in str(info.value)
    gs.assert_close(a, b, max_fraction_above_0=0.001)
    with pytest.raises(AssertionError):
        gs.assert_close(a, b, max_fraction_above_0=0.0)


def test_assert_close_silhouette_and_coverage():
    m = disk()
    sil = silhouette_by_hand(m)
    a, b = levels(), levels()
    sr, sc = np.argwhere(sil)[0]
    a[sr, sc, 0] += 2
    fa = frame(a / 255.0, m)
    fb = frame(b / 255.0, m)
    with pytest.raises(AssertionError, match="silhouette max 2 > 1"):
        gs.assert_close(fa, fb)
    gs.assert_close(fa, fb, silhouette_max_levels=2)
    m2 = m.copy()
    m2[sr, sc] = False
    with pytest.raises(AssertionError, match="1 coverage mismatches > 0"):
        gs.assert_close(fa, frame(b / 255.0, m2))


def test_deliberately_wrong_image_fails():
    rng = np.random.default_rng(0)
    img = rng.uniform(0, 1, (H, W, 3)).astype(np.float32)
    with pytest.raises(AssertionError):
        gs.assert_close(img[::-1], img)      # flipped
    gs.assert_close(img.copy(), img)


def test_size_mismatch_is_an_error_and_a_failed_assertion():
    with pytest.raises(ValueError, match="sizes differ"):
        gs.diff(levels(h=10, w=12), levels(h=12, w=10))
    with pytest.raises(AssertionError, match="a is 12x10, b is 12x11 pixels") as info:
        gs.assert_close(levels(h=10, w=12), levels(h=11, w=12))
    assert not isinstance(info.value, ValueError)


def test_bad_array_shape_is_an_error():
    with pytest.raises(ValueError, match="H, W, 3"):
        gs.diff(np.zeros((4, 4)), np.zeros((4, 4)))


def test_report_str_mentions_all_parts():
    text = str(gs.diff(levels(), levels()))
    for word in ("interior", "silhouette", "coverage mismatches", "only in a", "only in b",
                 "worst pixel", f"{W}x{H}"):
        assert word in text


def test_rounding_ties_count_only_within_the_float_tolerance():
    """A pixel 1 level apart whose float colours agree within max_float_error straddles a
    quantisation boundary: a tie, not an error.  One further than the tolerance still counts,
    and without a float tolerance nothing is a tie (the default verdict is unchanged)."""
    a = np.full((40, 40, 3), 0.3, np.float32)
    b = a.copy()
    boundary = np.float32(100.5 / 255)     # linear rint(x * 255): 100 -> 101 here
    a[20, 20] = boundary - np.float32(2e-7)
    b[20, 20] = boundary + np.float32(2e-7)
    report = gs.diff(a, b, srgb=False, max_float_error=1e-6)
    assert report.interior.at_1 == 1 and report.rounding_ties() == 1
    assert report.passed, report.failures()
    assert "rounding ties" in str(report)
    assert str(report).splitlines()[-1].startswith("  verdict: PASS (")  # print() says it
    plain = gs.diff(a, b, srgb=False)          # no float tolerance: 1/1444 > 0.05 %
    assert plain.rounding_ties() == 0 and not plain.passed
    assert str(plain).splitlines()[-1].startswith("  verdict: FAIL: ")
    b[20, 20] = boundary + np.float32(3e-3)            # still 1 level, but 3e-3 apart in float
    far = gs.diff(a, b, srgb=False, max_float_error=1e-6)
    assert far.interior.at_1 == 1 and far.rounding_ties() == 0
    assert any("above 0 levels" in f for f in far.failures()), far.failures()


def test_two_float_images_compare_in_srgb_levels_as_they_display():
    """The one default: two float images are measured in sRGB levels (what glshade compare
    measures and the picture shows), linear when asked; GL against the NumPy reference in
    linear levels (its accuracy targets); untagged stored levels stay linear."""
    b = np.full((H, W, 3), 0.02, np.float32)           # dark: sRGB levels are finer here
    a = b.copy()
    a[4, 4] = 0.03
    rep = gs.diff(a, b)
    srgb_step = int(gs.quantize(np.float32([0.03]), srgb=True)[0]) - \
        int(gs.quantize(np.float32([0.02]), srgb=True)[0])
    assert rep.levels == "sRGB" and rep.error[4, 4] == srgb_step == 9
    assert "compared as they display" in rep.encoding
    lin = gs.diff(a, b, srgb=False)
    assert lin.levels == "linear" and lin.error[4, 4] == 3
    assert gs.assert_close(b, b).levels == "sRGB"
    # stored 8-bit levels without a tag: linear, as quantize() makes them
    assert gs.diff(gs.quantize(a), gs.quantize(b)).levels == "linear"
    assert gs.diff(a, gs.quantize(b)).levels == "linear"


def test_gl_against_the_reference_is_judged_in_linear_levels():
    scene = gs.Scene(meshes=[gs.icosphere(2)], lights=[gs.DirectionalLight()],
                     camera=gs.Camera(eye=(0, 0, 3)))
    ref = gs.render_reference(scene, "phong", (24, 24))
    with gs.Renderer(size=(24, 24)) as r:
        gl = r.render(scene, "phong")
        other = r.render(scene, "gouraud")
    rep = gs.diff(gl, ref)
    assert rep.levels == "linear" and "accuracy targets" in rep.encoding
    assert gs.diff(ref, gl).levels == "linear"
    assert gs.diff(gl, other).levels == "sRGB"        # two GL frames: as displayed
    assert gs.diff(gl, ref, srgb=True).levels == "sRGB"

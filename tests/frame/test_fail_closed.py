"""Comparisons fail closed: a change anywhere in an image fails every path (gs.diff,
gs.assert_close, glshade diff); sizes that differ are a failed comparison naming both; the
levels compared, and any encoding assumed, are stated; one verdict line; the heat-map carries
its scale."""
import numpy as np
import pytest
from PIL import Image

import glshade as gs
from glshade.cli.main import main
from glshade.frame import colour_chunks, png_info
from glshade.pixeldiff import EncodingMismatchError

H, W = 40, 48


def rendered():
    """A float frame like a render: a shaded disk on a grey background."""
    r, c = np.mgrid[0:H, 0:W]
    mask = (r - 20) ** 2 + (c - 24) ** 2 <= 144
    color = np.stack([r / H, c / W, 0.5 + 0 * r], -1).astype(np.float32)
    color[~mask] = 0.2
    return gs.Frame(color=color, mask=mask)


def png(path, pixels, srgb: bool | None = True):
    """An RGB(A) PNG, tagged sRGB / linear, or untagged (None)."""
    chunks = [] if srgb is None else colour_chunks(srgb)
    Image.fromarray(pixels).save(path, format="PNG", pnginfo=png_info(chunks))
    return path


@pytest.fixture
def pair(tmp_path):
    """An RGBA baseline and an RGB image of the same frame with a 10x10 yellow square painted
    in its background."""
    f = rendered()
    base = f.save(tmp_path / "base.png", alpha=True)
    pixels = f.to_uint8(srgb=True)
    assert not f.mask[:10, :10].any()
    pixels[:10, :10] = (255, 255, 0)
    return f, base, png(tmp_path / "painted.png", pixels)


def test_a_square_in_the_background_of_an_rgb_image_fails_everywhere(pair, capsys):
    f, base, painted = pair
    rep = gs.diff(painted, base)
    assert not rep.passed and rep.background.at_2_or_more == 100
    assert rep.verdict().startswith("FAIL: background max 131 > 1 levels (100 px of a")
    assert not gs.diff(base, painted).passed               # either order
    with pytest.raises(AssertionError, match="background max 131"):
        gs.assert_close(painted, base)
    with pytest.raises(AssertionError, match="background max 131"):
        gs.assert_close(painted, f)                         # against the Frame itself
    capsys.readouterr()
    assert main(["diff", str(painted), str(base)]) == 1
    assert "background max 131 > 1 levels" in capsys.readouterr().out


def test_the_same_rgb_image_unpainted_passes(pair, tmp_path):
    f, base, _ = pair
    saved = f.save(tmp_path / "saved.png")     # plain RGB with glshade's coverage chunk
    assert gs.assert_close(saved, base).coverage.startswith("a: its coverage chunk")
    plain = tmp_path / "plain.png"             # plain RGB without one
    Image.open(saved).save(plain)
    rep = gs.assert_close(plain, base)
    assert rep.background.pixels == (~f.mask).sum() and rep.background.max == 0
    assert main(["diff", str(plain), str(base)]) == 0


def test_a_square_in_the_background_of_two_frames_or_their_saved_pngs_fails(tmp_path, capsys):
    """Frames and the plain RGB PNGs glshade saves of them show their backgrounds: the pixels
    neither covers are compared too, so a square painted there fails (gs.diff, glshade diff);
    an RGBA baseline's transparent background is not compared."""
    f = rendered()
    g = gs.Frame(color=f.color.copy(), mask=f.mask)
    g.color[:10, :10] = (1.0, 1.0, 0.0)
    rep = gs.diff(g, f)
    assert not rep.passed and rep.background_of == "both"
    assert rep.background.pixels == (~f.mask).sum() and rep.background.at_2_or_more == 100
    assert "px that neither image covers differ" in rep.verdict()
    a, b = g.save(tmp_path / "g.png"), f.save(tmp_path / "f.png")
    capsys.readouterr()
    assert main(["diff", str(a), str(b)]) == 1
    out = capsys.readouterr().out
    assert "background (neither covers): " in out and "neither image covers differ" in out
    assert gs.diff(f, f.save(tmp_path / "same.png")).passed
    assert gs.diff(g.save(tmp_path / "ga.png", alpha=True), f).passed   # transparent there


def test_size_mismatch_is_a_failed_comparison_naming_both_sizes(tmp_path, capsys):
    a = png(tmp_path / "a.png", np.zeros((4, 4, 3), np.uint8))
    b = png(tmp_path / "b.png", np.zeros((5, 4, 3), np.uint8))
    capsys.readouterr()
    assert main(["diff", str(a), str(b)]) == 1
    out = capsys.readouterr().out
    assert out.startswith("FAIL: image sizes differ: A") and "4x4" in out and "4x5" in out
    with pytest.raises(AssertionError, match="a is 4x4, b is 4x5 pixels"):
        gs.assert_close(a, b)


def test_one_verdict_line_and_the_levels_are_named(pair, tmp_path, capsys):
    f, base, _ = pair
    plain = f.save(tmp_path / "plain.png")
    capsys.readouterr()
    assert main(["diff", str(plain), str(base), "--heatmap", str(tmp_path / "h.png")]) == 0
    out = capsys.readouterr().out
    assert sum(line.lstrip().startswith(("verdict:", "PASS", "FAIL")) for line in
               out.splitlines()) == 1, out
    assert "errors in 8-bit sRGB levels" in out and "sRGB chunk" in out


def test_an_untagged_png_against_a_tagged_one_says_what_it_assumed(pair, tmp_path, capsys):
    f, base, _ = pair
    untagged = png(tmp_path / "u.png", f.to_uint8(srgb=True), srgb=None)
    rep = gs.diff(untagged, base)
    assert rep.levels == "sRGB" and "u.png (untagged 8-bit PNG), assumed sRGB" in rep.encoding
    capsys.readouterr()
    assert main(["diff", str(untagged), str(base)]) == 0
    assert "u.png (untagged 8-bit PNG), assumed sRGB" in capsys.readouterr().out
    linear = f.save(tmp_path / "lin.png", srgb=False, alpha=True)
    assert gs.diff(f, linear).levels == "linear"            # a float frame follows the file
    assert gs.diff(f, base).levels == "sRGB"
    with pytest.raises(EncodingMismatchError, match="a holds linear levels"):
        gs.diff(linear, base)
    with pytest.raises(EncodingMismatchError, match="srgb=True: b holds linear levels"):
        gs.diff(f, linear, srgb=True)


def test_an_8_bit_srgb_frame_is_compared_in_srgb_levels():
    """It used to be compared with the float frame quantised linear: 73 levels apart."""
    f = rendered()
    eight = gs.Frame(color=f.to_uint8(srgb=True), mask=f.mask, srgb=True)
    rep = gs.diff(eight, f)
    assert rep.levels == "sRGB" and rep.passed and rep.covered.max == 0


def test_heatmap_carries_its_scale(pair, tmp_path):
    _, base, painted = pair
    out = gs.diff(painted, base).heatmap(tmp_path / "h.png")
    with Image.open(out) as im:
        px = np.asarray(im.convert("RGB"))
    assert px.shape[0] > H and px.shape[1] > W
    assert px[:10, :10].tolist() == [[[255, 255, 255]] * 10] * 10   # the square: the max
    bar = px[:H, W + 4:W + 16]            # the colour bar: white (255 levels) down to black
    assert bar[0].tolist() == [[255, 255, 255]] * 12 and bar[-1].tolist() == [[0, 0, 0]] * 12
    labels = px[:, W + 16:]
    assert (labels < 128).any()           # tick labels are drawn
    assert (px[H:, :W] < 128).any()       # the unit line under the map


def test_the_figure_says_when_no_pixel_carries_coverage():
    a = np.full((4, 4, 3), 0.5, np.float32)
    b = a.copy()
    b[1, 1] = 0.6
    assert gs.diff(a, b).figure().startswith(
        "max 15 sRGB levels over all 16 px (neither image carries coverage); 1 px")
    f = rendered()
    assert f"over the {f.mask.sum():,} px both images cover" in gs.diff(f, f).figure()

"""The colour policy of docs/colour.md: frame.save() with no options writes what displays
right -- sRGB for a float frame, exactly its own levels for an 8-bit frame -- with the PNG
chunks of that encoding; linear only when asked."""
import numpy as np
import pytest
from PIL import Image

import glshade as gs
from glshade.io.images import png_encoding, read_image


def frame(dtype="float32", srgb=False):
    color = np.linspace(0, 1, 4 * 5 * 3, dtype=np.float32).reshape(4, 5, 3)
    if dtype == "uint8":
        color = gs.quantize(color, srgb=srgb)
    return gs.Frame(color=color, mask=np.ones((4, 5), bool), srgb=srgb)


def test_float_frame_saves_srgb_by_default_and_linear_when_asked(tmp_path):
    f = frame()
    assert png_encoding(f.save(tmp_path / "d.png")) == "sRGB"
    np.testing.assert_array_equal(read_image(tmp_path / "d.png"), f.to_uint8(srgb=True))
    assert png_encoding(f.save(tmp_path / "l.png", srgb=False)) == "linear"
    np.testing.assert_array_equal(read_image(tmp_path / "l.png"), f.to_uint8())
    assert png_encoding(f.save(tmp_path / "d16.png", bits=16)) == "sRGB"
    np.testing.assert_array_equal(read_image(tmp_path / "d16.png"),
                                  gs.quantize(f.color, srgb=True, bits=16))


@pytest.mark.parametrize("srgb", [True, False])
def test_8_bit_frame_saves_its_own_levels_with_their_chunk(tmp_path, srgb):
    f = frame("uint8", srgb)
    out = f.save(tmp_path / "x.png")            # used to raise for an sRGB frame
    assert png_encoding(out) == ("sRGB" if srgb else "linear")
    np.testing.assert_array_equal(read_image(out), f.color)
    with pytest.raises(gs.GlshadeError, match="srgb: this 8-bit frame holds"):
        f.save(tmp_path / "y.png", srgb=not srgb)     # re-encoding would round twice


def test_srgb_8_bit_render_saves_and_compares_as_srgb(tmp_path):
    """render(dtype="uint8", srgb=True) -> save() -> the file, tagged sRGB, equals the frame;
    gs.diff of the file and the float render compares sRGB levels (within GL's 1 level)."""
    scene = gs.Scene(meshes=[gs.icosphere(2)], lights=[gs.DirectionalLight((0, 0, -1))])
    eight = gs.render(scene, size=(40, 32), dtype="uint8", srgb=True)
    out = eight.save(tmp_path / "s.png", alpha=True)
    assert png_encoding(out) == "sRGB"
    np.testing.assert_array_equal(read_image(out)[..., :3], eight.color)
    rep = gs.diff(gs.render(scene, size=(40, 32)), out)
    assert rep.levels == "sRGB" and rep.covered.max <= 1 and rep.covered.pixels > 300
    with Image.open(out) as im:
        assert "srgb" in im.info

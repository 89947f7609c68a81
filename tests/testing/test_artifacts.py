"""Failure pictures say how their pixels are encoded: expected.png / actual.png hold linear
levels (gAMA 1.0, as Frame.save writes them), the panel is one sRGB picture (sRGB + gAMA
chunks) whose frame cells are the sRGB encoding of those levels."""
import numpy as np
from PIL import Image

from glshade.frame import Frame, quantize
from glshade.pixeldiff import diff
from glshade.testing.artifacts import LINE, MARGIN, write_failure


def _chunks(path):
    with Image.open(path) as im:
        return im.info.get("srgb"), im.info.get("gamma")


def test_failure_pictures_carry_their_colour_chunks(tmp_path):
    rng = np.random.default_rng(3)
    color = rng.uniform(0, 1, (40, 200, 3)).astype(np.float32)
    mask = np.ones((40, 200), bool)
    actual = Frame(color=color, mask=mask)
    expected = np.concatenate([quantize(color * 0.9), np.full((40, 200, 1), 255, np.uint8)], -1)
    report = diff(actual, expected)
    head = ["one", "two"]
    files = write_failure(tmp_path, expected, actual, report, head)
    assert _chunks(files["panel"]) == (0, 0.45455)           # sRGB, perceptual; gAMA 1/2.2
    assert _chunks(files["heatmap"]) == (0, 0.45455)
    for kind in ("expected", "actual"):
        assert _chunks(files[kind]) == (None, 1.0), kind     # linear levels
    # the panel's cells show those levels sRGB-encoded (pictures are 200 px wide: not enlarged)
    with Image.open(files["panel"]) as im:
        panel = np.asarray(im.convert("RGB"))
    top = MARGIN + (len(head) + 1 + 3) * LINE                # the heat caption has three lines
    shown = panel[top:top + 40, MARGIN:MARGIN + 200]
    levels = np.asarray(Image.open(files["expected"]))[..., :3]
    assert np.array_equal(shown, quantize(levels / 255.0, srgb=True))
    assert not np.array_equal(shown, levels)                 # negative control: not raw levels
    x = MARGIN + 200 + MARGIN
    assert np.array_equal(panel[top:top + 40, x:x + 200],   # the levels compared, encoded
                          quantize(actual.to_uint8() / 255.0, srgb=True))


def test_panel_captions_fit_their_pictures_at_the_plugin_size(tmp_path, monkeypatch):
    """At 256 px (the plugin's default size) no caption line is cut short ("magenta: only
    e..." was); the report names which image is a and which is b."""
    from glshade.testing import artifacts

    shortened = []
    fit = artifacts._fit

    def recording(text, width, font):
        out = fit(text, width, font)
        if out != text:
            shortened.append(text)
        return out

    monkeypatch.setattr(artifacts, "_fit", recording)
    color = np.random.default_rng(4).uniform(0, 1, (256, 256, 3)).astype(np.float32)
    mask = np.ones((256, 256), bool)
    mask[:, :3] = False
    actual = Frame(color=color, mask=mask)
    expected = np.concatenate([quantize(color * 0.9), np.full((256, 256, 1), 255, np.uint8)], -1)
    write_failure(tmp_path, expected, actual, diff(actual, expected), ["head"])
    assert shortened == []
    assert fit("x" * 400, 256, artifacts_font()) != "x" * 400   # control: _fit does shorten


def artifacts_font():
    from PIL import ImageFont

    from glshade.testing.artifacts import FONT_SIZE
    return ImageFont.load_default(size=FONT_SIZE)

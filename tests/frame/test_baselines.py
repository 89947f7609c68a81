"""Baselines that carry coverage: frame.save(alpha=True), 16-bit PNG and .npy baselines, and
the coverage rule diff / assert_close use for each kind of input (no GL)."""
import struct
import zlib

import numpy as np
import pytest
from PIL import Image

import glshade as gs
from glshade.io.images import ImageFileError, read_image

H, W = 40, 48


def disk(radius=12.0, centre=(20, 24)):
    r, c = np.mgrid[0:H, 0:W]
    return (r - centre[0]) ** 2 + (c - centre[1]) ** 2 <= radius ** 2


def shaded_frame(mask=None):
    """A Frame like a render: a smooth gradient on a disk, a grey background elsewhere."""
    mask = disk() if mask is None else mask
    r, c = np.mgrid[0:H, 0:W]
    color = np.stack([r / H, c / W, 0.5 + 0 * r], -1).astype(np.float32)
    color[~mask] = 0.3
    return gs.Frame(color=color, mask=mask)


@pytest.mark.parametrize("name, kwargs", [("rgba8.png", {}), ("rgba16.png", {"bits": 16}),
                                          ("rgba.npy", {})])
def test_save_alpha_writes_coverage(tmp_path, name, kwargs):
    f = shaded_frame()
    out = f.save(tmp_path / name, alpha=True, **kwargs)
    arr = read_image(out)
    assert arr.shape == (H, W, 4)
    full = {np.uint8: 255, np.uint16: 65535, np.float32: 1.0}[arr.dtype.type]
    np.testing.assert_array_equal(arr[..., 3], np.where(f.mask, full, 0))
    if name == "rgba8.png":
        with Image.open(out) as im:
            assert im.mode == "RGBA"
        np.testing.assert_array_equal(arr[..., :3], f.to_uint8(srgb=True))   # sRGB by default
    if name == "rgba16.png":
        np.testing.assert_array_equal(arr[..., :3], gs.quantize(f.color, srgb=True, bits=16))


def test_save_without_alpha_is_unchanged(tmp_path):
    f = shaded_frame()
    assert read_image(f.save(tmp_path / "x.png")).shape == (H, W, 3)
    assert read_image(f.save(tmp_path / "x.npy")).shape == (H, W, 3)


@pytest.mark.parametrize("baseline", ["rgba8.png", "rgba16.png", "rgba.npy", "rgb8.png",
                                      "rgb16.png", "rgb.npy", "uint8 array", "rgba array"])
def test_identical_pixels_never_fail(tmp_path, baseline):
    f = shaded_frame()
    if baseline.endswith("array"):
        b = f.to_uint8()
        if baseline == "rgba array":
            b = np.concatenate([b, (255 * f.mask[..., None]).astype(np.uint8)], -1)
    else:
        stem, ext = baseline.split(".")
        b = f.save(tmp_path / baseline, alpha=stem.startswith("rgba"),
                   bits=16 if stem.endswith("16") else 8)
    rep = gs.assert_close(f, b)
    assert rep.coverage_mismatches == 0 and rep.interior.max == 0 and rep.silhouette.max == 0
    assert rep.interior.pixels + rep.silhouette.pixels == f.mask.sum()   # the Frame's coverage
    # the other way round too: the baseline as the image under test
    assert gs.diff(b, f).passed


def test_report_says_which_coverage_rule(tmp_path):
    f = shaded_frame()
    rgba = f.save(tmp_path / "b.png", alpha=True)
    saved = f.save(tmp_path / "s.png")            # plain RGB, its coverage in the glCV chunk
    rgb = tmp_path / "c.png"                      # plain RGB without it (another tool's copy)
    Image.open(saved).save(rgb)
    assert gs.diff(f, saved).coverage == (
        "a: its Frame's coverage; b: its coverage chunk (glCV, as glshade saved it); where "
        "neither covers, their backgrounds (both shown: no alpha)")
    assert gs.diff(f, rgba).coverage == "a: its Frame's coverage; b: its alpha channel"
    assert gs.diff(f, rgb).coverage == \
        "a: its Frame's coverage; b: a's, and a's background elsewhere (b is plain RGB)"
    assert gs.diff(rgb, rgba).coverage == \
        "b: its alpha channel; a: b's, and b's background elsewhere (a is plain RGB)"
    assert gs.diff(rgb, rgb).coverage.startswith("neither image carries coverage")
    m = np.ones((H, W), bool)
    assert gs.diff(f, rgb, mask_b=m).coverage == "a: its Frame's coverage; b: the mask given"
    assert "coverage: a: its Frame's coverage; b: its alpha channel" in str(gs.diff(f, rgba))


def test_plain_rgb_baselines_use_the_frames_coverage_and_its_background(tmp_path):
    """A plain RGB image is judged on the other side's coverage, and its pixels outside that
    coverage must show the other side's background: a different background fails (it used to
    pass unseen), the same one passes, and the report counts those pixels apart."""
    f = shaded_frame()
    b = f.to_uint8()
    rep = gs.assert_close(f, b)
    assert rep.coverage_mismatches == 0 and rep.background.pixels == (~f.mask).sum()
    assert rep.background.max == 0 and rep.background_of == "a"
    b[~f.mask] = 200                          # a different background
    with pytest.raises(AssertionError, match="background max 124 > 1 levels"):
        gs.assert_close(f, b)
    with pytest.raises(AssertionError, match="background max 124 > 1 levels"):
        gs.assert_close(b, f)                 # either side may be the plain one
    everything = np.ones((H, W), bool)
    with pytest.raises(AssertionError, match="coverage mismatches"):
        gs.assert_close(f, b, mask_b=everything)


def test_an_edge_shift_fails_by_coverage_not_by_levels(tmp_path):
    f = shaded_frame()
    moved = shaded_frame(disk(centre=(20, 25)))
    baseline = moved.save(tmp_path / "moved.png", alpha=True)
    with pytest.raises(AssertionError) as info:
        gs.assert_close(f, baseline)
    msg = str(info.value)
    assert "coverage mismatches > 0" in msg and "interior max" not in msg.split("\n")[0]
    rep = gs.diff(f, baseline)
    assert rep.interior.max == 0 and rep.coverage_mismatches == (disk() ^ moved.mask).sum()


def test_16_bit_colour_is_read_at_16_bits(tmp_path):
    """Pillow would truncate 16-bit colour to its high byte; glshade decodes all 16 bits, so
    a value just below a level's rounding edge stays on the right level."""
    color = np.full((4, 4, 3), (100.49 / 255), np.float32)
    f = gs.Frame(color=color, mask=np.ones((4, 4), bool))
    path = f.save(tmp_path / "x.png", srgb=False, bits=16)
    arr = read_image(path)
    assert arr.dtype == np.uint16
    np.testing.assert_array_equal(arr, gs.quantize(color, bits=16))
    assert gs.diff(f, path).interior.max == 0


def _png16(pixels, filters):
    """A 16-bit RGB(A) PNG whose row r uses PNG filter ``filters[r]`` (written by hand)."""
    h, w, ch = pixels.shape
    bpp = 2 * ch
    rows = [np.frombuffer(pixels[r].astype(">u2").tobytes(), np.uint8).astype(int)
            for r in range(h)]
    raw = b""
    for r, kind in enumerate(filters):
        x, up = rows[r], rows[r - 1] if r else np.zeros_like(rows[r])
        out = []
        for i in range(len(x)):
            a = x[i - bpp] if i >= bpp else 0
            c = up[i - bpp] if i >= bpp else 0
            b = up[i]
            p = a + b - c
            paeth = min((abs(p - a), 0, a), (abs(p - b), 1, b), (abs(p - c), 2, c))[2]
            pred = [0, a, b, (a + b) // 2, paeth][kind]
            out.append((x[i] - pred) % 256)
        raw += bytes([kind]) + bytes(out)

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(
            ">I", zlib.crc32(tag + data) & 0xFFFFFFFF)
    ihdr = struct.pack(">IIBBBBB", w, h, 16, 2 if ch == 3 else 6, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw))
            + chunk(b"IEND", b""))


@pytest.mark.parametrize("channels", [3, 4])
def test_16_bit_png_every_filter_type(tmp_path, channels):
    rng = np.random.default_rng(channels)
    pixels = rng.integers(0, 65536, (5, 6, channels)).astype(np.uint16)
    path = tmp_path / "f.png"
    path.write_bytes(_png16(pixels, [0, 1, 2, 3, 4]))
    np.testing.assert_array_equal(read_image(path), pixels)


def test_bad_image_files_name_the_file(tmp_path):
    bad = tmp_path / "x.png"
    bad.write_bytes(b"\x89PNG\r\n\x1a\n" + b"\x00" * 40)
    with pytest.raises(ImageFileError, match="x.png"):
        read_image(bad)
    with pytest.raises(ImageFileError, match="no such file"):
        gs.diff(tmp_path / "none.png", tmp_path / "none.png")

"""quantize() and Frame.save (no GL).

8-bit output follows llvmpipe: rint(float32(clamp(c, 0, 1)) * 255), round half to even, the
multiply done in float32; sRGB encoding only when asked; saving is atomic.
"""
import struct
import zlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import glshade as gs
import glshade.frame as frame_mod


def llvmpipe_rule(c, bits=8):
    """Independent statement of the rule, one value at a time."""
    scale = np.float32((1 << bits) - 1)
    out = []
    for x in np.asarray(c, dtype=np.float64).ravel():
        if np.isnan(x):
            x = 0.0
        x = min(max(x, 0.0), 1.0)
        out.append(int(np.rint(np.float32(x) * scale)))
    return np.array(out).reshape(np.shape(c))


def make_frame(h=5, w=7, seed=0, lo=0.0, hi=1.0):
    rng = np.random.default_rng(seed)
    color = rng.uniform(lo, hi, (h, w, 3)).astype(np.float32)
    return gs.Frame(color=color, mask=np.ones((h, w), bool))


# --------------------------------------------------------------------------- quantize

@pytest.mark.parametrize("level, expected", [(0.5, 0), (1.5, 2), (2.5, 2), (3.5, 4),
                                             (127.5, 128), (128.5, 128), (254.5, 254)])
def test_quantize_exact_halves_round_to_even(level, expected):
    c = level / 255
    # precondition: the float32 product really is an exact half, so only half-to-even decides
    assert np.float32(c) * np.float32(255) == np.float32(level)
    q = gs.quantize(np.full((1, 1, 3), c))
    assert q.dtype == np.uint8
    assert q.tolist() == [[[expected] * 3]]


def test_quantize_matches_llvmpipe_rule_on_a_dense_sweep():
    k = np.arange(256)
    c = np.concatenate([k / 255, (k + 0.5) / 255, (k + 0.49) / 255, (k + 0.51) / 255,
                        np.random.default_rng(1).uniform(-0.1, 1.1, 4000)])
    c = c[: len(c) // 3 * 3].reshape(-1, 1, 3)
    q = gs.quantize(c)
    assert q.dtype == np.uint8
    np.testing.assert_array_equal(q, llvmpipe_rule(c))


def test_quantize_every_level_round_trips():
    k = np.arange(256, dtype=np.float64)
    q = gs.quantize(np.repeat((k / 255)[:, None, None], 3, axis=2))
    np.testing.assert_array_equal(q[:, 0, 0], k.astype(np.uint8))


def test_quantize_multiplies_in_float32_not_float64():
    # A value whose float64 product rounds differently from the float32 one would expose
    # a float64 multiply; find one and check quantize follows float32.
    c = (np.arange(1, 2_000_001) / 2_000_001.0).astype(np.float64)
    f32 = np.rint(c.astype(np.float32) * np.float32(255))
    f64 = np.rint(c * 255.0)
    differ = np.nonzero(f32 != f64)[0]
    assert len(differ) > 0  # such values exist; otherwise this test could not tell them apart
    sample = c[differ[:30]]
    q = gs.quantize(np.repeat(sample[:, None, None], 3, axis=2))[:, 0, 0]
    np.testing.assert_array_equal(q, f32[differ[:30]].astype(np.uint8))


def test_quantize_clamps_and_maps_nan_to_zero():
    c = np.array([[[-1.0, -1e-9, 1.0 + 1e-6], [2.0, np.inf, -np.inf], [np.nan, np.nan, 0.5]]])
    q = gs.quantize(c)
    assert q.tolist() == [[[0, 0, 255], [255, 255, 0], [0, 0, 128]]]


def test_quantize_srgb_only_when_asked():
    c = np.full((1, 1, 3), 0.5)
    assert gs.quantize(c).tolist() == [[[128] * 3]]
    assert gs.quantize(c, srgb=False).tolist() == [[[128] * 3]]
    assert gs.quantize(c, srgb=True).tolist() == [[[188] * 3]]
    # endpoints fixed, NaN still 0, out-of-range still clamped
    assert gs.quantize(np.array([[[0.0, 1.0, np.nan]]]), srgb=True).tolist() == [[[0, 255, 0]]]
    assert gs.quantize(np.array([[[-3.0, 7.0, 0.0]]]), srgb=True).tolist() == [[[0, 255, 0]]]


def test_srgb_encode_is_iec_61966():
    x = np.array([0.0, 0.001, 0.0031308, 0.01, 0.18, 0.5, 1.0])
    expected = np.where(x <= 0.0031308, 12.92 * x, 1.055 * x ** (1 / 2.4) - 0.055)
    np.testing.assert_allclose(frame_mod.linear_to_srgb(x), expected, rtol=1e-15, atol=1e-15)


def test_quantize_16_bit():
    c = np.array([[[0.0, 0.5, 1.0], [-1.0, 2.0, np.nan], [1 / 3, 0.25, 0.75]]])
    q = gs.quantize(c, bits=16)
    assert q.dtype == np.uint16
    np.testing.assert_array_equal(q, llvmpipe_rule(c, bits=16))
    assert q[0, 0].tolist() == [0, 32768, 65535]  # 32767.5 is a half: to even
    assert q[0, 1].tolist() == [0, 65535, 0]


def test_to_uint8_uses_quantize():
    f = make_frame(lo=-0.2, hi=1.2)
    np.testing.assert_array_equal(f.to_uint8(), llvmpipe_rule(f.color))
    np.testing.assert_array_equal(f.to_uint8(srgb=True), gs.quantize(f.color, srgb=True))
    assert f.size == (7, 5)


# --------------------------------------------------------------------------- PNG decoding

def decode_png(data: bytes):
    """Minimal PNG decoder (non-interlaced, RGB, 8 or 16 bit, all five filters)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, ihdr = 8, b"", None
    while pos < len(data):
        n, tag = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        (crc,) = struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])
        assert crc == zlib.crc32(tag + body) & 0xFFFFFFFF, tag
        if tag == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif tag == b"IDAT":
            idat += body
        pos += 12 + n
    w, h, depth, ctype, _, _, interlace = ihdr
    assert ctype == 2 and interlace == 0, ihdr
    bpp = 3 * depth // 8
    stride = w * bpp
    raw = zlib.decompress(idat)
    rows, prev = [], bytearray(stride)
    for r in range(h):
        ftype, line = (raw[r * (stride + 1)],
                       bytearray(raw[r * (stride + 1) + 1:(r + 1) * (stride + 1)]))
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if ftype == 1:
                line[i] = (line[i] + a) & 255
            elif ftype == 2:
                line[i] = (line[i] + b) & 255
            elif ftype == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif ftype == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 255
        rows.append(bytes(line))
        prev = line
    dtype = ">u2" if depth == 16 else np.uint8
    pixels = np.frombuffer(b"".join(rows), dtype=dtype).reshape(h, w, 3)
    return depth, pixels.astype(np.uint16 if depth == 16 else np.uint8)


# --------------------------------------------------------------------------- Frame.save

def test_save_png_8_bit(tmp_path):
    f = make_frame(lo=-0.1, hi=1.1)
    out = f.save(tmp_path / "a.png", srgb=False)
    assert Path(out) == tmp_path / "a.png"
    with Image.open(out) as im:
        assert im.format == "PNG" and im.mode == "RGB" and im.size == (7, 5)
        pixels = np.asarray(im)
    np.testing.assert_array_equal(pixels, llvmpipe_rule(f.color))
    depth, decoded = decode_png(out.read_bytes())
    assert depth == 8
    np.testing.assert_array_equal(decoded, pixels)


def test_save_png_8_bit_srgb(tmp_path):
    f = gs.Frame(color=np.full((2, 3, 3), 0.5, np.float32), mask=np.ones((2, 3), bool))
    with Image.open(f.save(tmp_path / "lin.png", srgb=False)) as im:
        assert np.asarray(im).max() == 128 == np.asarray(im).min()
    with Image.open(f.save(tmp_path / "default.png")) as im:   # a float frame: sRGB
        assert np.asarray(im).max() == 188 == np.asarray(im).min()
    with Image.open(f.save(tmp_path / "srgb.png", srgb=True)) as im:
        assert np.asarray(im).max() == 188 == np.asarray(im).min()


def test_save_png_16_bit(tmp_path):
    f = make_frame(h=6, w=9, seed=3, lo=-0.1, hi=1.1)
    f.color[0, 0] = (0.0, 0.5, 1.0)
    out = f.save(tmp_path / "deep.png", srgb=False, bits=16)
    expected = llvmpipe_rule(f.color, bits=16)
    # the documented values: rint(c * 65535) of the clamped colour
    np.testing.assert_array_equal(expected, np.rint(np.clip(f.color, 0, 1).astype(np.float32)
                                                    * np.float32(65535)))
    depth, decoded = decode_png(out.read_bytes())
    assert depth == 16
    np.testing.assert_array_equal(decoded, expected)
    # readable by Pillow, same size; Pillow reduces 48-bit RGB to 8 bits per channel
    with Image.open(out) as im:
        im.load()
        assert im.format == "PNG" and im.size == (9, 6)
        pixels = np.asarray(im)
    if pixels.dtype == np.uint8:
        assert np.abs(pixels.astype(float) - expected / 257.0).max() <= 1.0
    else:
        np.testing.assert_array_equal(pixels, expected)


def test_save_npy_exact_round_trip(tmp_path):
    f = make_frame(lo=-3.0, hi=5.0)  # linear and unclamped: values outside 0..1 survive
    f.color[1, 2] = (np.inf, -0.0, 1e-40)
    out = f.save(tmp_path / "c.npy")
    back = np.load(out)
    assert back.dtype == np.float32 and back.shape == f.color.shape
    assert back.tobytes() == f.color.tobytes()


def test_save_npy_float64_colour_becomes_float32(tmp_path):
    color = np.random.default_rng(5).uniform(0, 1, (3, 4, 3))
    f = gs.Frame(color=color, mask=np.ones((3, 4), bool))
    back = np.load(f.save(tmp_path / "c.npy"))
    assert back.dtype == np.float32
    np.testing.assert_array_equal(back, color.astype(np.float32))


def test_save_extension_is_case_insensitive(tmp_path):
    f = make_frame()
    with Image.open(f.save(tmp_path / "UP.PNG")) as im:
        assert im.size == (7, 5)
    assert np.load(f.save(tmp_path / "UP.NPY")).shape == (5, 7, 3)


@pytest.fixture
def no_writes(monkeypatch):
    """Fail loudly if save() gets as far as creating a file."""
    def boom(*args, **kwargs):
        raise AssertionError("save() started writing before validating its arguments")
    monkeypatch.setattr(frame_mod, "atomic_write", boom)


@pytest.mark.parametrize("name", ["a.jpg", "a.tiff", "a", "a.png.bak", "a.exr"])
def test_save_rejects_unknown_extension(tmp_path, no_writes, name):
    with pytest.raises(gs.GlshadeError) as info:
        make_frame().save(tmp_path / name)
    assert ".png" in str(info.value) and ".npy" in str(info.value)
    assert list(tmp_path.iterdir()) == []


def test_save_rejects_missing_folder(tmp_path, no_writes):
    path = tmp_path / "missing" / "a.png"
    with pytest.raises(gs.GlshadeError) as info:
        make_frame().save(path)
    assert "missing" in str(info.value) and "does not exist" in str(info.value)
    assert not (tmp_path / "missing").exists()


@pytest.mark.parametrize("bits", [0, 1, 12, 32, "8", None])
@pytest.mark.parametrize("name", ["a.png", "a.npy"])
def test_save_rejects_bad_bits(tmp_path, no_writes, bits, name):
    with pytest.raises(gs.GlshadeError) as info:
        make_frame().save(tmp_path / name, bits=bits)
    assert str(info.value).startswith("bits:") and "8 or 16" in str(info.value)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("bits", [8.0, 16.0])
def test_save_float_bits_rejected_or_honoured(tmp_path, bits):
    # 16.0 == 16 passes an ``in (8, 16)`` check; it must then either work like 16 or be
    # rejected with a GlshadeError -- not crash with a bare TypeError from ``1 << 16.0``.
    f = make_frame()
    try:
        out = f.save(tmp_path / "a.png", bits=bits)
    except gs.GlshadeError as exc:
        assert str(exc).startswith("bits:")
        assert list(tmp_path.iterdir()) == []
    else:
        depth, decoded = decode_png(out.read_bytes())
        assert depth == int(bits)
        np.testing.assert_array_equal(decoded, llvmpipe_rule(f.color, bits=int(bits)))


OLD = b"previous contents, must survive a failed save"


@pytest.mark.parametrize("name", ["img.png", "img.npy"])
@pytest.mark.parametrize("exc", [OSError("disk full"), KeyboardInterrupt()])
def test_save_is_atomic_when_the_write_fails_midway(tmp_path, monkeypatch, name, exc):
    path = tmp_path / name
    path.write_bytes(OLD)

    def half_write(fileobj, *args, **kwargs):
        fileobj.write(b"\x89PNG\r\n\x1a\n half a file")
        fileobj.flush()
        raise exc

    monkeypatch.setattr(frame_mod, "_write_png", half_write)
    monkeypatch.setattr(frame_mod.np, "save", half_write)
    with pytest.raises(type(exc)):
        make_frame().save(path)
    assert path.read_bytes() == OLD
    assert sorted(p.name for p in tmp_path.iterdir()) == [name], "temporary file left behind"


def test_save_is_atomic_when_the_rename_fails(tmp_path, monkeypatch):
    path = tmp_path / "img.png"
    path.write_bytes(OLD)

    def fail_replace(src, dst):
        assert Path(src).exists() and Path(src).parent == tmp_path  # complete temp sibling
        raise PermissionError("rename refused")

    monkeypatch.setattr(frame_mod.os, "replace", fail_replace)
    with pytest.raises(PermissionError):
        make_frame().save(path)
    assert path.read_bytes() == OLD
    assert [p.name for p in tmp_path.iterdir()] == ["img.png"]


def test_save_replaces_existing_file_on_success(tmp_path):
    path = tmp_path / "img.npy"
    path.write_bytes(OLD)
    f = make_frame()
    f.save(path)
    np.testing.assert_array_equal(np.load(path), f.color)
    assert [p.name for p in tmp_path.iterdir()] == ["img.npy"]


def test_save_never_exposes_a_partial_file(tmp_path, monkeypatch):
    # While the data is being written, the destination path must not exist yet.
    path = tmp_path / "new.png"
    real = frame_mod._write_png
    seen = []

    def spy(fileobj, pixels, *chunks):
        seen.append(path.exists())
        real(fileobj, pixels, *chunks)

    monkeypatch.setattr(frame_mod, "_write_png", spy)
    make_frame().save(path)
    assert seen == [False] and path.exists()
    assert not [p for p in tmp_path.iterdir() if p.name != "new.png"]


# ---- the fast path against the definition, bit for bit ---------------------------

def definition(c, srgb=False, bits=8):
    """The formula quantize() had before its fast path: float64 sRGB, then
    rint(float32(clip(c, 0, 1)) * (2^bits - 1)), NaN -> 0."""
    if srgb:
        c = frame_mod.linear_to_srgb(c)
    c = np.clip(np.nan_to_num(np.asarray(c).astype(np.float32), nan=0.0), 0.0, 1.0)
    return np.rint(c * np.float32((1 << bits) - 1)).astype(np.uint8 if bits == 8 else np.uint16)


def hard_float32_values():
    """Every 1009th float32 in [0, 1], +-40 ulps around every linear and sRGB rounding point
    (found by inverting the float64 formulas), specials and NaNs with payloads."""
    spread = np.arange(0, 0x3F800001, 1009, dtype=np.uint32).view(np.float32)
    k = np.arange(256) + 0.5
    inv_srgb = np.where(k / 255 <= 0.04045, k / 255 / 12.92, ((k / 255 + 0.055) / 1.055) ** 2.4)
    points = np.concatenate([k / 255, k / 65535 * 257, inv_srgb]).astype(np.float32)
    near = (points.view(np.int32)[:, None] + np.arange(-40, 41, dtype=np.int32)).view(np.float32)
    specials = np.array([0x7FC00000, 0x7FC000FF, 0x7F800001, 0xFFC00000, 0x7F800000, 0xFF800000,
                         0x80000000, 0x00000001, 0x3F800001, 0xBF800000],
                        np.uint32).view(np.float32)
    c = np.concatenate([spread, near.ravel(), specials, np.float32([-0.1, 1.7, 3e38])])
    return c[: len(c) // 3 * 3].reshape(-1, 1, 3)


@pytest.mark.parametrize("srgb, bits", [(False, 8), (True, 8), (False, 16)])
def test_fast_quantize_equals_the_definition(srgb, bits):
    c = hard_float32_values()
    assert c.dtype == np.float32 and np.isnan(c).sum() >= 4
    np.testing.assert_array_equal(gs.quantize(c, srgb=srgb, bits=bits), definition(c, srgb, bits))


@pytest.mark.parametrize("srgb", [False, True])
def test_quantize_of_an_rgba_view_is_a_view_with_the_same_levels(srgb):
    """GL frames' colour is the RGB view of the RGBA readback; quantize works on the whole
    block and returns the RGB view of its result."""
    rgba = np.random.default_rng(5).uniform(-0.2, 1.2, (70, 90, 4)).astype(np.float32)
    rgba[3, 4, :3] = (np.nan, np.inf, -np.inf)
    view = rgba[..., :3]
    q = gs.quantize(view, srgb=srgb)
    assert q.shape == (70, 90, 3) and q.dtype == np.uint8
    np.testing.assert_array_equal(q, definition(view, srgb))
    np.testing.assert_array_equal(q, gs.quantize(np.ascontiguousarray(view), srgb=srgb))
    assert (q[3, 4] == (0, 255, 0)).all()


def test_float64_srgb_keeps_the_float64_encoding():
    # float64 input is sRGB-encoded before rounding to float32, as the definition says
    c = np.random.default_rng(7).uniform(0, 1, (50, 40, 3))
    np.testing.assert_array_equal(gs.quantize(c, srgb=True), definition(c, True))


@pytest.mark.parametrize("bits", [8, 16])
def test_quantize_of_huge_and_nan_values_is_silent(bits):
    """3e38 * 255 overflows to inf in float32: that is 255 (or 65535), with no RuntimeWarning."""
    import warnings

    c = np.float32([[[3e38, -3e38, np.nan], [np.inf, 0.5, -np.inf]]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        q = gs.quantize(c, bits=bits)
    top = (1 << bits) - 1
    assert q.tolist() == [[[top, 0, 0], [top, round(0.5 * top), 0]]]


@pytest.mark.parametrize("bits", [8, 16])
def test_srgb_quantize_of_a_signalling_nan_is_silent_and_zero(bits):
    """Widening a signalling NaN (float32 0x7F800001) to float64 raises the invalid flag: the
    sRGB encode does that widening (16-bit sRGB and linear_to_srgb), and NaN is handled
    input there (it quantises to 0), so it must not warn."""
    import warnings

    snan = np.array([0x7F800001, 0xFF800001, 0x7FC00000], np.uint32).view(np.float32)
    c = np.concatenate([snan, np.float32([0.5, 0.5, 0.5])]).reshape(1, 2, 3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        q = gs.quantize(c, srgb=True, bits=bits)
        enc = frame_mod.linear_to_srgb(snan)
    assert q[0, 0].tolist() == [0, 0, 0] and q[0, 1, 0] > 0 and np.isnan(enc).all()


def test_saved_files_get_the_umask_mode_without_anyone_setting_the_umask(tmp_path, monkeypatch):
    """The umask is process-wide: reading it means setting it, which races with threads."""
    import os
    import stat

    old = os.umask(0o027)
    try:
        def no_umask(*args):
            raise AssertionError("os.umask called while saving")
        monkeypatch.setattr(os, "umask", no_umask)
        path = make_frame().save(tmp_path / "a.png")
        monkeypatch.undo()
    finally:
        os.umask(old)
    assert stat.S_IMODE(path.stat().st_mode) == 0o640
    assert [p.name for p in tmp_path.iterdir()] == ["a.png"]   # no temporary left behind

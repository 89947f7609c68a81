"""PNG encoding (glshade.png): every compression decodes to the levels Pillow's writer gave
before the encoder was replaced, with the same colour chunks; 16-bit too; without the
optional deflate libraries the standard library's zlib writes the same pixels; bad
compression values are one-line errors that write nothing."""
import io
import struct
import zlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import glshade as gs
import glshade.png as png_mod
from glshade.frame import Frame, colour_chunks, png_info
from glshade.io.images import png_coverage
from glshade.png import COVERAGE_TAG, check_compression, coverage_chunk, deflater, encode_png

ASSETS = Path(__file__).resolve().parents[2] / "assets"
COMPRESSIONS = ["fast", "small", 0, 1, 6, 9]


def chunks(data: bytes) -> list[tuple[bytes, bytes]]:
    """Every (tag, body) of a PNG, CRCs checked."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, out = 8, []
    while pos < len(data):
        n, tag = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        assert struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])[0] == zlib.crc32(tag + body)
        out.append((tag, body))
        pos += 12 + n
    return out


def pillow_png(pixels: np.ndarray, srgb: bool) -> bytes:
    """What Frame.save wrote for 8-bit levels before glshade.png: Pillow, its colour chunks."""
    buf = io.BytesIO()
    Image.fromarray(pixels).save(buf, format="PNG", pnginfo=png_info(colour_chunks(srgb)))
    return buf.getvalue()


def decoded(data: bytes) -> np.ndarray:
    with Image.open(io.BytesIO(data)) as im:
        return np.asarray(im)


@pytest.fixture(scope="module")
def rendered(make_renderer):
    """A real 8-bit sRGB GL frame (the torus asset) and a float frame of the same scene."""
    scene = gs.load_scene(ASSETS / "torus.toml").scene
    r = make_renderer((96, 64))
    return (r.render(scene, "phong", dtype="uint8", srgb=True), r.render(scene, "phong"))


@pytest.mark.parametrize("compression", COMPRESSIONS)
@pytest.mark.parametrize("alpha", [False, True])
def test_every_compression_decodes_to_the_levels_pillow_wrote(rendered, tmp_path,
                                                              compression, alpha):
    frame = rendered[0]
    levels = frame.to_uint8(srgb=True)
    if alpha:
        levels = np.dstack([levels, (frame.mask * 255).astype(np.uint8)])
    out = frame.save(tmp_path / "a.png", srgb=True, alpha=alpha, compression=compression)
    data, before = out.read_bytes(), pillow_png(levels, srgb=True)
    np.testing.assert_array_equal(decoded(data), decoded(before))
    np.testing.assert_array_equal(decoded(data), levels)
    assert [c for c in chunks(data) if c[0] not in (b"IDAT", COVERAGE_TAG)] == \
        [c for c in chunks(before) if c[0] != b"IDAT"]   # IHDR, sRGB + gAMA, IEND
    # plain RGB carries its coverage in glshade's private chunk; RGBA in its alpha
    assert (COVERAGE_TAG in [c[0] for c in chunks(data)]) == (not alpha)
    if not alpha:
        np.testing.assert_array_equal(png_coverage(out), frame.mask)


@pytest.mark.parametrize("srgb", [False, True])
def test_colour_chunks_are_those_pillow_wrote(rendered, tmp_path, srgb):
    levels = rendered[1].to_uint8(srgb=srgb)
    data = rendered[1].save(tmp_path / "a.png", srgb=srgb).read_bytes()
    tags = [c for c in chunks(data) if c[0] not in (b"IDAT", COVERAGE_TAG)]
    assert tags == [c for c in chunks(pillow_png(levels, srgb)) if c[0] != b"IDAT"]
    assert (b"sRGB", b"\x00") in tags if srgb else (b"gAMA", struct.pack(">I", 100000)) in tags


@pytest.mark.parametrize("compression", ["fast", "small", 3])
def test_sixteen_bit_levels_survive_every_compression(rendered, tmp_path, compression):
    frame = rendered[1]
    data = frame.save(tmp_path / "a.png", srgb=False, bits=16, compression=compression).read_bytes()
    with Image.open(io.BytesIO(data)) as im:
        assert im.mode.startswith("RGB") and chunks(data)[0][1][8] == 16   # 16-bit RGB
    idat = zlib.decompress(b"".join(body for tag, body in chunks(data) if tag == b"IDAT"))
    h, w = frame.color.shape[:2]
    rows = np.frombuffer(idat, np.uint8).reshape(h, 1 + w * 6)
    assert set(rows[:, 0]) == {1}                  # Sub, undone here by a running sum
    levels = np.cumsum(rows[:, 1:].reshape(h, w, 6).astype(np.uint64), axis=1) % 256
    words = (levels[..., 0::2] * 256 + levels[..., 1::2]).astype(np.uint16)
    np.testing.assert_array_equal(words, gs.quantize(frame.color, bits=16))


def test_without_the_deflate_libraries_zlib_writes_the_same_pixels(rendered, monkeypatch):
    levels = rendered[0].to_uint8(srgb=True)
    with_libs = {c: encode_png(levels, compression=c) for c in COMPRESSIONS}
    monkeypatch.setattr(png_mod, "_isal", lambda: None)
    monkeypatch.setattr(png_mod, "_libdeflate", lambda: None)
    png_mod._deflater.cache_clear()
    try:
        assert deflater("fast")[0] == "zlib 1" and deflater("small")[0] == "zlib 9"
        for c, data in with_libs.items():
            np.testing.assert_array_equal(decoded(encode_png(levels, compression=c)),
                                          decoded(data))
    finally:
        png_mod._deflater.cache_clear()


def test_fast_is_faster_to_write_and_small_is_smaller(rendered):
    levels = rendered[0].to_uint8(srgb=True)
    assert len(encode_png(levels, compression="small")) < len(encode_png(levels,
                                                                           compression="fast"))
    assert len(encode_png(levels, compression=0)) > len(encode_png(levels, compression=1))


@pytest.mark.parametrize("bad", ["fastest", 10, -1, 2.0, True, None])
def test_a_bad_compression_is_one_line_and_writes_nothing(rendered, tmp_path, bad):
    with pytest.raises(gs.GlshadeError, match=r"^compression: expected 'fast', 'small' or a "
                                              r"level 0-9, got ") as info:
        rendered[0].save(tmp_path / "a.png", srgb=True, compression=bad)
    assert "\n" not in str(info.value)
    assert list(tmp_path.iterdir()) == []


def test_compression_accepts_a_level_as_text():
    assert check_compression("7") == 7 and check_compression("small") == "small"


def test_pixels_must_be_rgb_or_rgba_levels():
    with pytest.raises(gs.GlshadeError, match="^pixels: expected"):
        encode_png(np.zeros((4, 4), np.uint8))
    with pytest.raises(gs.GlshadeError, match="^pixels: expected"):
        encode_png(np.zeros((4, 4, 3), np.float32))


def test_frame_save_uses_the_fast_encoder_by_default(rendered, tmp_path):
    frame: Frame = rendered[0]
    data = frame.save(tmp_path / "a.png", srgb=True).read_bytes()
    assert data == encode_png(frame.to_uint8(srgb=True),
                              colour_chunks(True) + [coverage_chunk(frame.mask)], "fast")


def test_glshade_render_takes_a_compression_option(tmp_path, capsys):
    from glshade.cli.main import main

    out = tmp_path / "a.png"
    assert main(["render", str(ASSETS / "torus.toml"), "-o", str(out), "--size", "24x16",
                 "--compression", "small"]) == 0
    data = out.read_bytes()
    srgb = (b"sRGB", b"\x00") in chunks(data)
    theirs = colour_chunks(srgb) + [coverage_chunk(png_coverage(out))]
    assert data == encode_png(decoded(data), theirs, "small")
    assert data != encode_png(decoded(data), theirs, "fast")
    with pytest.raises(SystemExit):
        main(["render", str(ASSETS / "torus.toml"), "-o", str(out), "--compression", "max"])
    assert "--compression: expected 'fast', 'small' or a level 0-9, got 'max'" in \
        capsys.readouterr().err


def test_packed_rgb_gathers_the_rgb_of_an_rgba_readback_exactly():
    """to_uint8 of an 8-bit frame packs the RGB view of its RGBA readback with one np.take;
    the levels are NumPy's own strided copy's, for every way a view can reach it."""
    from glshade.frame import packed_rgb

    rng = np.random.default_rng(3)
    for h, w in ((1, 1), (5, 7), (64, 48)):
        rgba = rng.integers(0, 256, (h, w, 4), dtype=np.uint8)
        views = [rgba[..., :3], rgba[::-1, :, :3], rgba[:, ::-1, :3], rgba[..., 1:],
                 rgba[..., [2, 1, 0]], rgba[1:, 1:, :3], np.ascontiguousarray(rgba[..., :3]),
                 rgba.astype(np.float32)[..., :3]]
        for v in views:
            got = packed_rgb(v)
            assert got.flags.c_contiguous and got.shape == v.shape and got.dtype == v.dtype
            np.testing.assert_array_equal(got, np.ascontiguousarray(v))
        if h > 1:   # (1, 1, 3) counts as contiguous: returned as it is, as before
            assert not np.shares_memory(packed_rgb(rgba[..., :3]), rgba)   # a copy
    frame = Frame(color=rgba[..., :3], mask=np.ones((h, w), bool), shading="phong",
                  backend="gl")
    np.testing.assert_array_equal(frame.to_uint8(), rgba[..., :3])


def test_8bit_render_saves_the_same_png_levels_through_the_packed_path(renderer, tmp_path):
    sc = gs.Scene(meshes=[gs.icosphere(3)], lights=[gs.PointLight(position=(2, 2, 3))],
                  camera=gs.Camera(eye=(0, 0, 3.2)))
    for srgb in (False, True):
        frame = renderer.render(sc, dtype="uint8", srgb=srgb)
        assert not frame.color.flags.c_contiguous          # the RGB view of the readback
        path = frame.save(tmp_path / f"s{srgb}.png", srgb=srgb)
        with Image.open(path) as im:
            np.testing.assert_array_equal(np.asarray(im), np.ascontiguousarray(frame.color))

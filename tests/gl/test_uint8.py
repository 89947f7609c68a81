"""8-bit frames: ``render(..., dtype="uint8")`` API, MSAA coverage, the CLI and
batch using the 8-bit target for 8-bit outputs.  The bit-exact comparison over the whole
GL-vs-reference matrix is in tests/reference/test_gl_vs_reference.py."""
import helpers
import numpy as np
import pytest
from PIL import Image

import glshade as gs


def scene():
    return helpers.scene("torus", "mixed16", "perspective", "phong", ns=32.0)


def test_uint8_frame_is_levels_and_refuses_what_it_cannot_be(renderer, tmp_path):
    u = renderer.render(scene(), dtype="uint8")
    f = renderer.render(scene())
    assert u.color.dtype == np.uint8 and u.srgb is False
    np.testing.assert_array_equal(u.to_uint8(), f.to_uint8())
    with pytest.raises(gs.GlshadeError, match="srgb"):
        u.to_uint8(srgb=True)      # linear levels cannot be re-encoded without rounding twice
    with pytest.raises(gs.GlshadeError, match="bits"):
        u.save(tmp_path / "a.png", bits=16)
    with pytest.raises(gs.GlshadeError, match="npy"):
        u.save(tmp_path / "a.npy")
    u.save(tmp_path / "a.png")
    np.testing.assert_array_equal(np.asarray(Image.open(tmp_path / "a.png")), f.to_uint8())
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.png"]


def test_srgb_frame_saves_its_own_levels(renderer, tmp_path):
    s = renderer.render(scene(), dtype="uint8", srgb=True)
    assert s.srgb is True
    s.save(tmp_path / "s.png", srgb=True)
    np.testing.assert_array_equal(np.asarray(Image.open(tmp_path / "s.png")), s.color)
    s.save(tmp_path / "d.png")                    # the default: its own levels, tagged sRGB
    with Image.open(tmp_path / "d.png") as im:
        assert "srgb" in im.info and np.array_equal(np.asarray(im), s.color)
    with pytest.raises(gs.GlshadeError, match="srgb"):
        s.save(tmp_path / "l.png", srgb=False)    # linear would round twice
    # the encoding happened on the GPU: the levels are not the linear ones
    assert (s.color.astype(int) - renderer.render(scene(), dtype="uint8").color).max() > 50


@pytest.mark.parametrize("kwargs, field", [({"dtype": "float16"}, "dtype"),
                                           ({"dtype": "uint8", "srgb": 1}, "srgb"),
                                           ({"srgb": True}, "srgb")])
def test_bad_dtype_arguments_name_the_field(renderer, kwargs, field):
    with pytest.raises(gs.SceneError, match=field):
        renderer.render(scene(), **kwargs)
    with pytest.raises(gs.SceneError, match=field):
        gs.render(scene(), size=(8, 8), backend="reference", **kwargs)


def test_reference_backend_quantises_for_uint8():
    ref = gs.render(scene(), size=(48, 40), backend="reference")
    for srgb in (False, True):
        u = gs.render(scene(), size=(48, 40), backend="reference", dtype="uint8", srgb=srgb)
        np.testing.assert_array_equal(u.color, ref.to_uint8(srgb))
        assert u.srgb is srgb


def test_msaa_uint8_coverage_equals_float_coverage(make_renderer):
    """Resolved uint8 alpha of 2 of 4 samples is 127 or 128: still 'not covered', as 0.5 is."""
    r = make_renderer((128, 128), samples=4)
    for mesh in ("ico3", "torus", "cube"):
        sc = helpers.scene(mesh, "point", "perspective", "phong", ns=32.0)
        f, u = r.render(sc), r.render(sc, dtype="uint8")
        partial = (f.__dict__["_mask"].alpha > 0) & (f.__dict__["_mask"].alpha < 1)
        assert partial.sum() > 50            # the silhouette really is antialiased
        np.testing.assert_array_equal(u.mask, f.mask)
        # colour: the resolve averages 8-bit samples, so it may differ from the float average
        assert np.abs(u.color.astype(int) - f.to_uint8()).max() <= 1


def test_cli_and_batch_pick_their_8bit_targets(tmp_path):
    """glshade render draws only linear 8-bit outputs into RGBA8 (sRGB ones are encoded
    exactly from float); glshade batch, built for throughput, draws 8-bit sRGB PNGs into GL's
    sRGB8 target too (docs/colour.md names it the one exception)."""
    from glshade.batch.worker import _frame_dtype
    from glshade.cli.render import eight_bit_only, frame_source

    assert eight_bit_only(["a.png", "b.gif"], 8)
    assert not eight_bit_only(["a.png"], 16) and not eight_bit_only(["a.png", "a.npy"], 8)
    with frame_source("gl", (32, 24), eight_bit=True) as src:
        frame = src.draw(scene(), "phong")
    assert frame.color.dtype == np.uint8 and not frame.srgb
    # sRGB outputs stay float and are encoded exactly when saved (docs/colour.md): GL's sRGB8
    # target is within 1 level only
    with frame_source("gl", (32, 24), eight_bit=True, srgb=True) as src:
        assert src.draw(scene(), "phong").color.dtype == np.float32
    with frame_source("gl", (32, 24)) as src:
        assert src.draw(scene(), "phong").color.dtype == np.float32

    class Job:
        bits, srgb, output = 8, False, "x/out.PNG"
    assert _frame_dtype(Job) == {"dtype": "uint8", "srgb": False}
    Job.srgb = True
    assert _frame_dtype(Job) == {"dtype": "uint8", "srgb": True}
    Job.srgb, Job.bits = False, 16
    assert _frame_dtype(Job) == {}
    Job.bits, Job.output = 8, "x/out.npy"
    assert _frame_dtype(Job) == {}


def test_gl_unorm8_conversion_is_quantize_on_a_dense_sweep(renderer):
    """2^20 evenly spaced values in [0, 1] (and the 256 exact levels) written by a shader into
    RGBA8: GL's conversion is glshade.quantize exactly.  Into sRGB8_A8 llvmpipe's encoder is
    within one level of glshade's float64 encoding (exact on the linear segment)."""
    from glshade.gl.target import GL_FRAMEBUFFER_SRGB, GL_SRGB8_ALPHA8

    n = 1024
    ctx = renderer.ctx
    with ctx:
        prog = ctx.program(
            vertex_shader="#version 330\nin vec2 p; void main() { gl_Position = vec4(p, 0, 1); }",
            fragment_shader="#version 330\nout vec4 o; void main() { int i = int(gl_FragCoord.y)"
                            " * 1024 + int(gl_FragCoord.x); float c = i < 256 ? float(i) / 255.0"
                            " : float(i) / 1048575.0; o = vec4(c, c, c, 1.0); }")
        vbo = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], np.float32).tobytes())
        vao = ctx.vertex_array(prog, [(vbo, "2f", "p")])
        got = {}
        ctx.disable(ctx.CULL_FACE | ctx.DEPTH_TEST)   # the renderer's frames leave them on
        for srgb in (False, True):
            tex = ctx.texture((n, n), 4, dtype="f1",
                              internal_format=GL_SRGB8_ALPHA8 if srgb else None)
            fbo = ctx.framebuffer([tex])
            fbo.use()
            fbo.viewport = (0, 0, n, n)
            if srgb:
                ctx.enable_direct(GL_FRAMEBUFFER_SRGB)
            vao.render()
            ctx.disable_direct(GL_FRAMEBUFFER_SRGB)
            got[srgb] = np.frombuffer(fbo.read(components=4), np.uint8).reshape(-1, 4)[:, 0]
            fbo.release(), tex.release()
        vao.release(), vbo.release(), prog.release()
    i = np.arange(n * n)
    c = np.where(i < 256, np.float32(i) / np.float32(255), np.float32(i) / np.float32(n * n - 1))
    c = np.repeat(c.astype(np.float32)[:, None, None], 3, axis=2)
    np.testing.assert_array_equal(got[False], gs.quantize(c)[:, 0, 0])
    off = got[True].astype(int) - gs.quantize(c, srgb=True)[:, 0, 0]
    assert np.abs(off).max() == 1             # not exact: llvmpipe's encoder approximates
    assert (off != 0).mean() < 0.10           # measured 6.8 % of a uniform sweep
    assert not off[c[:, 0, 0] <= 0.0031308].any()


def test_depth_is_read_with_the_frame_and_converted_on_first_access(renderer):
    from glshade.frame import DepthFromWindow
    from glshade.gl.target import window_depth_from_native
    from glshade.plan.transforms import view_depth_from_window

    sc = scene()
    frame = renderer.render(sc, depth=True)
    pending = frame.__dict__["_depth"]
    assert isinstance(pending, DepthFromWindow)         # nothing converted yet
    renderer.render(sc.replace(camera=helpers.camera("orthographic")), depth=True)
    window = window_depth_from_native(pending.window)    # the 24-bit buffer's uint32 readback
    want = np.where(frame.mask, view_depth_from_window(window, sc.camera), np.inf)
    depth = frame.depth                                  # converts now, from its own readback
    assert depth.dtype == np.float32 and frame.depth is depth
    np.testing.assert_array_equal(depth, want.astype(np.float32))
    assert np.isfinite(depth[frame.mask]).all() and np.isinf(depth[~frame.mask]).all()
    assert renderer.render(sc).depth is None
    u = renderer.render(sc, depth=True, dtype="uint8")
    np.testing.assert_array_equal(u.depth, depth)        # the 8-bit target keeps depth

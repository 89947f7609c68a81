"""The 24-bit depth buffer is read back as GL_UNSIGNED_INT (about half the time of GL_FLOAT
on llvmpipe) and converted on first use: the window depth, and so ``frame.depth``, must be
the very values GL's own float readback gives."""
from dataclasses import replace

import helpers
import numpy as np

from glshade.gl.target import window_depth_from_native
from glshade.plan.transforms import view_depth_from_window


def test_uint_readback_converts_to_gl_float_readback_for_every_24_bit_value(renderer):
    """Every z24 in 0 .. 2^24 - 1, in four 4096 x 1024 slabs: uploaded as float k / (2^24 - 1)
    (GL stores k), read back both ways; the conversion must agree with GL's GL_FLOAT path."""
    seen = 0
    with renderer.lock, renderer.ctx as ctx:
        for slab in range(4):
            k = np.arange(slab << 22, (slab + 1) << 22, dtype=np.int64)
            tex = ctx.depth_texture((4096, 1024),
                                    data=(k / 0xFFFFFF).astype(np.float32).tobytes())
            fbo = ctx.framebuffer(depth_attachment=tex)
            native = np.empty((1024, 4096), np.uint32)
            fbo.read_into(native, components=1, attachment=-1, dtype="u4")
            gl_float = np.empty((1024, 4096), np.float32)
            fbo.read_into(gl_float, components=1, attachment=-1, dtype="f4")
            fbo.release()
            tex.release()
            np.testing.assert_array_equal(native.reshape(-1) >> 8, k)   # GL kept every value
            np.testing.assert_array_equal(window_depth_from_native(native), gl_float)
            seen += k.size
    assert seen == 1 << 24
    f = np.array([[0.25]], np.float32)
    assert window_depth_from_native(f) is f      # reversed-Z's float32 readback: as it is


def test_frame_depth_equals_the_float_readback_path(renderer):
    for camera in (helpers.camera("perspective"), helpers.camera("orthographic")):
        sc = helpers.scene("torus", "mixed16", "perspective", "phong").replace(camera=camera)
        frame = renderer.render(sc, depth=True, dtype="uint8")
        assert frame.__dict__["_depth"].window.dtype == np.uint32     # the native readback
        with renderer.lock, renderer.ctx:
            target = renderer._target("u1")
            gl_float = np.empty(frame.mask.shape, np.float32)
            target.fbo.read_into(gl_float, components=1, attachment=-1, dtype="f4")
        want = np.where(frame.mask, view_depth_from_window(gl_float, sc.camera), np.inf)
        np.testing.assert_array_equal(frame.depth, want.astype(np.float32))
        assert np.isfinite(frame.depth[frame.mask]).all() and frame.mask.mean() > 0.05
    rev = sc.replace(camera=replace(sc.camera, depth="reversed"))
    pending = renderer.render(rev, depth=True).__dict__["_depth"]
    assert pending.window.dtype == np.float32        # float32 depth: read natively as float

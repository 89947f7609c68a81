"""Offscreen render targets: colour (RGBA32F, RGBA8 or sRGB8_A8) + depth (24-bit, or float32
for reversed-Z), optional MSAA, and readback.

GL's rows start at the bottom, but glshade draws upside down (transforms.FRAMEBUFFER_FLIP), so
the framebuffer's first row is the image's top row and readback needs no flip or copy.

Formats: "f4" keeps the shader's float output unclamped (the oracle path); "u1" lets GL clamp
and quantise to 8 bits (a quarter of the bytes to write and read back); "srgb8" also has GL
sRGB-encode on write (GL_FRAMEBUFFER_SRGB is enabled only while this target draws).

Depth: "standard" is moderngl's GL_DEPTH_COMPONENT24, cleared to 1; "reversed" re-specifies
the depth texture (and the MSAA depth renderbuffer, so the resolve blit's formats match) as
GL_DEPTH_COMPONENT32F before the framebuffers are made, cleared to 0.
"""
from __future__ import annotations

import numpy as np

from glshade.gl.clip_control import (
    make_float_depth_renderbuffer,
    make_float_depth_texture,
    renderbuffer_internal_format,
    texture_internal_format,
)
from glshade.model.validate import check_frame_dtype

FORMATS = ("f4", "u1", "srgb8")
GL_SRGB8_ALPHA8 = 0x8C43
GL_FRAMEBUFFER_SRGB = 0x8DB9


class RenderTarget:
    """Framebuffers of one size and colour format in one context; readback into new arrays."""

    def __init__(self, ctx, size: tuple[int, int], samples: int = 1, fmt: str = "f4",
                 depth: str = "standard"):
        if fmt not in FORMATS:
            raise ValueError(f"fmt: expected one of {FORMATS}, got {fmt!r}")
        self.size, self.samples, self.fmt, self.depth = size, samples, fmt, depth
        self._ctx = ctx
        self._color = self._color_buffer(size, 0, renderbuffer=False)
        self._depth = ctx.depth_texture(size)
        if depth == "reversed":
            make_float_depth_texture(self._depth)
        self.fbo = ctx.framebuffer(color_attachments=[self._color],
                                   depth_attachment=self._depth)
        self._msaa = None
        if samples > 1:
            self._msaa_color = self._color_buffer(size, samples, renderbuffer=True)
            self._msaa_depth = ctx.depth_renderbuffer(size, samples=samples)
            if depth == "reversed":
                make_float_depth_renderbuffer(self._msaa_depth, samples)
            self._msaa = ctx.framebuffer(color_attachments=[self._msaa_color],
                                         depth_attachment=self._msaa_depth)

    def _color_buffer(self, size, samples: int, renderbuffer: bool):
        dtype = "f4" if self.fmt == "f4" else "f1"
        internal = GL_SRGB8_ALPHA8 if self.fmt == "srgb8" else None
        return self._ctx.texture(size, 4, samples=samples, dtype=dtype, internal_format=internal,
                                 renderbuffer=renderbuffer)

    @property
    def dtype(self):
        """NumPy dtype of the colour readback."""
        return np.float32 if self.fmt == "f4" else np.uint8

    def begin(self, background) -> None:
        """Bind the draw framebuffer and clear colour to ``background`` (alpha 0), depth to 1
        (0 for reversed-Z).  An sRGB target turns GL_FRAMEBUFFER_SRGB on, so the clear colour
        is encoded too."""
        fbo = self._msaa or self.fbo
        fbo.use()
        fbo.viewport = (0, 0) + tuple(self.size)
        if self.fmt == "srgb8":
            self._ctx.enable_direct(GL_FRAMEBUFFER_SRGB)
        r, g, b = background
        fbo.clear(r, g, b, 0.0, depth=0.0 if self.depth == "reversed" else 1.0)

    def finish(self) -> None:
        """Resolve multisampling (if any) into the single-sample framebuffer."""
        if self._msaa is not None:
            self._ctx.copy_framebuffer(self.fbo, self._msaa)
        if self.fmt == "srgb8":
            self._ctx.disable_direct(GL_FRAMEBUFFER_SRGB)

    def read_color(self) -> np.ndarray:
        """(H, W, 4) RGBA (float32, or uint8 levels), row 0 = top, read into a new array."""
        w, h = self.size
        rgba = np.empty((h, w, 4), dtype=self.dtype)
        self.fbo.read_into(rgba, components=4, dtype="f4" if self.fmt == "f4" else "f1")
        return rgba

    def read_depth(self) -> np.ndarray:
        """(H, W) float32 window depth in [0, 1], row 0 = top, in a new array."""
        return window_depth_from_native(self.read_depth_native())

    def read_depth_native(self) -> np.ndarray:
        """(H, W) depth as the buffer stores it, row 0 = top, in a new array: uint32 for the
        24-bit buffer (GL_UNSIGNED_INT: z24 in the top 24 bits; llvmpipe reads it in about
        half the time of GL_FLOAT, which converts every pixel), float32 window depth for
        reversed-Z.  :func:`window_depth_from_native` gives the float32 window depth."""
        w, h = self.size
        if self.depth == "reversed":
            z = np.empty((h, w), dtype=np.float32)
            self.fbo.read_into(z, components=1, attachment=-1, dtype="f4")
            return z
        raw = np.empty((h, w), dtype=np.uint32)
        self.fbo.read_into(raw, components=1, attachment=-1, dtype="u4")
        return raw

    def depth_formats(self) -> tuple[int, ...]:
        """GL's internal format of the depth texture (and of the MSAA depth renderbuffer)."""
        out: tuple[int, ...] = (texture_internal_format(self._depth),)
        if self._msaa is not None:
            out += (renderbuffer_internal_format(self._msaa_depth),)
        return out

    @property
    def object_count(self) -> int:
        return 3 if self._msaa is None else 6

    def release(self) -> None:
        for obj in (self.fbo, self._color, self._depth):
            obj.release()
        if self._msaa is not None:
            for obj in (self._msaa, self._msaa_color, self._msaa_depth):
                obj.release()



def target_format(dtype: str, srgb: bool) -> str:
    """The target format for ``Renderer.render``'s dtype / srgb arguments (checked)."""
    if not check_frame_dtype(dtype, srgb):
        return "f4"
    return "srgb8" if srgb else "u1"


Z24_MAX = np.float32(0xFFFFFF)


def window_depth_from_native(z: np.ndarray) -> np.ndarray:
    """Float32 window depth (H, W) in [0, 1] from :meth:`RenderTarget.read_depth_native`.

    A uint32 readback of the 24-bit buffer gives float32(z24) / float32(2^24 - 1), which is
    what GL's own GL_FLOAT readback returns for every one of the 2^24 values (checked on
    llvmpipe, tests/gl/test_depth_readback.py); float32 input is returned as is.
    """
    if z.dtype == np.float32:
        return z
    window = np.right_shift(z, 8).astype(np.float32)
    window /= Z24_MAX
    return window


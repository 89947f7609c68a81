"""The offscreen render target: RGBA32F colour + 24-bit depth, optional MSAA, and readback.

GL's rows start at the bottom, but glshade draws upside down (transforms.FRAMEBUFFER_FLIP), so
the framebuffer's first row is the image's top row and readback needs no flip or copy.
"""
from __future__ import annotations

import numpy as np


class RenderTarget:
    """Framebuffers of one size in one context; readback goes into preallocated arrays."""

    def __init__(self, ctx, size: tuple[int, int], samples: int = 1):
        self.size = size
        self.samples = samples
        self._ctx = ctx
        self._color = ctx.texture(size, 4, dtype="f4")
        self._depth = ctx.depth_texture(size)
        self.fbo = ctx.framebuffer(color_attachments=[self._color],
                                   depth_attachment=self._depth)
        self._msaa = None
        if samples > 1:
            self._msaa_color = ctx.renderbuffer(size, 4, samples=samples, dtype="f4")
            self._msaa_depth = ctx.depth_renderbuffer(size, samples=samples)
            self._msaa = ctx.framebuffer(color_attachments=[self._msaa_color],
                                         depth_attachment=self._msaa_depth)

    def begin(self, background) -> None:
        """Bind the draw framebuffer and clear colour to ``background`` (alpha 0), depth to 1."""
        fbo = self._msaa or self.fbo
        fbo.use()
        fbo.viewport = (0, 0) + tuple(self.size)
        r, g, b = background
        fbo.clear(r, g, b, 0.0, depth=1.0)

    def finish(self) -> None:
        """Resolve multisampling (if any) into the single-sample framebuffer."""
        if self._msaa is not None:
            self._ctx.copy_framebuffer(self.fbo, self._msaa)

    def read_color(self) -> np.ndarray:
        """(H, W, 4) float32 RGBA, row 0 = top, read straight into a new array."""
        w, h = self.size
        rgba = np.empty((h, w, 4), dtype=np.float32)
        self.fbo.read_into(rgba, components=4, dtype="f4")
        return rgba

    def read_depth(self) -> np.ndarray:
        """(H, W) float32 window depth in [0, 1], row 0 = top, in a new array."""
        w, h = self.size
        z = np.empty((h, w), dtype=np.float32)
        self.fbo.read_into(z, components=1, attachment=-1, dtype="f4")
        return z

    @property
    def object_count(self) -> int:
        return 3 if self._msaa is None else 6

    def release(self) -> None:
        for obj in (self.fbo, self._color, self._depth):
            obj.release()
        if self._msaa is not None:
            for obj in (self._msaa, self._msaa_color, self._msaa_depth):
                obj.release()

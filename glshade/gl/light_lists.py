"""The RGBA32I texture holding every tiled draw's light lists (glshade.plan.tiles), read by the
fragment stage with ``texelFetch`` (moderngl has no texture buffers).

One texture per renderer, rows of ``LIST_TEXTURE_WIDTH`` texels, grown (never shrunk) as
needed and reused; an upload whose data equals the previous one writes nothing.
"""
from __future__ import annotations

import numpy as np

LIGHT_LISTS_UNIT = 1          # texture unit of ``u_light_lists`` (BRDF tables use 0)
LIST_TEXTURE_WIDTH = 1024     # texels per row; lighting.glsl indexes (k & 1023, k >> 10)


class LightListTexture:
    """The list texture of one moderngl context."""

    def __init__(self, ctx):
        self._ctx = ctx
        self._texture = None
        self._data = np.zeros((0, 4), np.int32)
        self.uploads = 0      # writes that reached GL (for tests: unchanged lists write nothing)

    def upload(self, lists) -> list[int]:
        """Concatenate the (n, 4) ``data`` of each TileLists in ``lists``, upload it if it
        changed, and return each one's first texel (the shader's ``u_tile_base``)."""
        sizes = [len(x.data) for x in lists]
        bases = list(np.cumsum([0] + sizes[:-1]))
        data = np.concatenate([x.data for x in lists]) if lists else np.zeros((0, 4), np.int32)
        if not len(data) or np.array_equal(data, self._data):
            return [int(b) for b in bases]
        rows = -(-len(data) // LIST_TEXTURE_WIDTH)
        padded = np.zeros((rows * LIST_TEXTURE_WIDTH, 4), np.int32)
        padded[:len(data)] = data
        if self._texture is None or self._texture.height < rows:
            self.release()
            height = 1 << max(rows - 1, 0).bit_length()
            self._texture = self._ctx.texture((LIST_TEXTURE_WIDTH, height), 4, dtype="i4")
            self._texture.filter = (self._ctx.NEAREST, self._ctx.NEAREST)
        self._texture.write(padded.tobytes(), viewport=(0, 0, LIST_TEXTURE_WIDTH, rows))
        self._data = data
        self.uploads += 1
        return [int(b) for b in bases]

    def use(self) -> None:
        if self._texture is not None:
            self._texture.use(LIGHT_LISTS_UNIT)

    @property
    def object_count(self) -> int:
        return int(self._texture is not None)

    def release(self) -> None:
        if self._texture is not None:
            self._texture.release()
            self._texture = None
            self._data = np.zeros((0, 4), np.int32)

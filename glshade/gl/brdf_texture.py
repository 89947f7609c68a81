"""GPU copies of tabulated BRDFs: one RGB32F 3-D texture per table, uploaded once and reused.

The shader reads them with ``texelFetch`` only and interpolates itself (the same arithmetic as
the NumPy twin), so the sampler's filtering never matters; it is set to nearest anyway.
"""
from __future__ import annotations

import numpy as np

from glshade.gl.texture_cache import TextureCache

BRDF_TEXTURE_UNIT = 0   # texture unit of ``u_brdf_table`` in the mesh program


def texture_size(table) -> tuple[int, int, int]:
    """(width, height, depth) of a table's texture: (n_p, n_d, n_h) for an isotropic
    (n_h, n_d, n_p) table; (n, n, n * n) for an anisotropic (n, n, n, n) one, whose C-order
    values are then exactly that texture (depth index a_i * n + b_i)."""
    if table.values.ndim == 5:
        n = table.n
        return n, n, n * n
    n_h, n_d, n_p = table.shape
    return n_p, n_d, n_h


class BrdfTextures(TextureCache):
    """Textures of :class:`~glshade.model.brdf_table.BrdfTable` objects in one context, cached
    while the table is alive (freed on the next lookup after it is gone); ``get(table)`` gives
    the moderngl 3-D RGB32F texture holding ``table`` (:func:`texture_size`)."""

    def _upload(self, table):
        texture = self._ctx.texture3d(texture_size(table), 3,
                                      np.ascontiguousarray(table.values, np.float32).tobytes(),
                                      dtype="f4")
        texture.filter = (self._ctx.NEAREST, self._ctx.NEAREST)
        texture.repeat_x = texture.repeat_y = texture.repeat_z = False
        return texture

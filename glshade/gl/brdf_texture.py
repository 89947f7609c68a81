"""GPU copies of tabulated BRDFs: one RGB32F 3-D texture per table, uploaded once and reused.

The shader reads them with ``texelFetch`` only and interpolates itself (the same arithmetic as
the NumPy twin), so the sampler's filtering never matters; it is set to nearest anyway.
"""
from __future__ import annotations

import weakref
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import moderngl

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


class BrdfTextures:
    """Textures of :class:`~glshade.model.brdf_table.BrdfTable` objects in one context, cached
    while the table is alive (freed on the next lookup after it is gone)."""

    def __init__(self, ctx):
        self._ctx = ctx
        self._textures: dict[int, tuple[weakref.ref, moderngl.Texture3D]] = {}

    def get(self, table):
        """The moderngl 3-D RGB32F texture holding ``table`` (:func:`texture_size`)."""
        for tid in [k for k, (ref, _) in self._textures.items() if ref() is None]:
            self._textures.pop(tid)[1].release()
        entry = self._textures.get(id(table))
        if entry is None or entry[0]() is not table:
            texture = self._ctx.texture3d(texture_size(table), 3,
                                          np.ascontiguousarray(table.values, np.float32).tobytes(),
                                          dtype="f4")
            texture.filter = (self._ctx.NEAREST, self._ctx.NEAREST)
            texture.repeat_x = texture.repeat_y = texture.repeat_z = False
            entry = (weakref.ref(table), texture)
            self._textures[id(table)] = entry
        return entry[1]

    @property
    def object_count(self) -> int:
        return len(self._textures)

    def release(self) -> None:
        for _, texture in self._textures.values():
            texture.release()
        self._textures.clear()

"""One GPU texture per live Python object and context: the cache behind the material maps
(:mod:`glshade.gl.map_textures`) and the BRDF tables (:mod:`glshade.gl.brdf_texture`).

Entries are keyed by ``id(obj)`` with a weak reference beside them, so a texture is uploaded
once, reused while its object lives, and released on the next lookup after the object is gone
(an id reused by a new object is recognised by its dead or different reference).
"""
from __future__ import annotations

import weakref
from typing import Any


class TextureCache:
    """Base of the per-context texture caches: subclasses say how to upload (``_upload``)."""

    def __init__(self, ctx):
        self._ctx = ctx
        self._textures: dict[int, tuple[weakref.ref, Any]] = {}

    def get(self, obj):
        """The moderngl texture of ``obj``, uploaded by ``_upload`` on first use."""
        for tid in [k for k, (ref, _) in self._textures.items() if ref() is None]:
            self._textures.pop(tid)[1].release()
        entry = self._textures.get(id(obj))
        if entry is None or entry[0]() is not obj:
            entry = (weakref.ref(obj), self._upload(obj))
            self._textures[id(obj)] = entry
        return entry[1]

    def _upload(self, obj):
        raise NotImplementedError

    @property
    def object_count(self) -> int:
        """Textures held now."""
        return len(self._textures)

    def release(self) -> None:
        """Release every texture (the context is closing)."""
        for _, texture in self._textures.values():
            texture.release()
        self._textures.clear()

"""The session renderer of the pytest plugin: one backend, one GL context per image size.

Frames are 8-bit (``dtype="uint8"``: GL quantises into an RGBA8 target) when the session's
baselines are 8-bit PNGs, which is all such a comparison reads; float (``"float32"``) when they
are ``.npy``, or when the ini ``glshade_dtype`` or a call's ``dtype=`` asks for float.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

from glshade.model.errors import EGLError
from glshade.model.validate import check_size

DEFAULT_SIZE = (256, 256)
DTYPES = ("auto", "float32", "uint8")


def session_dtype(setting: str, baseline_format: str) -> str:
    """The frame dtype of ``glshade_renderer`` for the ini ``glshade_dtype`` (one of
    :data:`DTYPES`) and ``glshade_baseline_format`` ("png" or "npy"): "auto" renders 8-bit
    exactly when the baselines are PNGs (8-bit levels of the same pixels, bit for bit)."""
    setting = setting.strip().lower() or "auto"
    if setting not in DTYPES:
        raise ValueError(f"glshade_dtype: expected auto, float32 or uint8, got {setting!r}")
    if setting == "auto":
        return "uint8" if baseline_format == "png" else "float32"
    return setting


def render_frame(renderer, scene, shading: str, dtype: str, **options):
    """The Frame a snapshot test compares: ``dtype`` "uint8" (``Frame.color`` (H, W, 3) uint8
    levels, equal to ``to_uint8()`` of the float frame) or "float32" (linear float colour)."""
    return renderer.render(scene, shading, dtype=dtype, **options)


class SnapshotRenderer:
    """``render(scene_or_path, shading="phong", size=None, dtype=None, **options) -> Frame`` on
    ``backend`` "gl" or "reference".  size None: the scene file's size, else ``default_size``.
    dtype None: ``default_dtype`` (the plugin passes :func:`session_dtype`).  GL renderers are
    made on first use of a size and kept until :meth:`close`."""

    def __init__(self, backend: str = "gl", default_size=DEFAULT_SIZE,
                 default_dtype: str = "float32"):
        if backend not in ("gl", "reference"):
            raise ValueError(f"--glshade-backend: expected gl or reference, got {backend!r}")
        self.backend = backend
        self.default_size = tuple(default_size)
        self.default_dtype = default_dtype
        self._renderers: dict[tuple[int, int], Any] = {}   # a Renderer or ReferenceRenderer

    def render(self, scene, shading: str = "phong", size=None, dtype: str | None = None,
               **options):
        """A Frame of ``scene`` (a :class:`glshade.Scene`, a scene file path, or a mesh file
        path in the default studio, as ``gs.render``); size (W, H) or N for N x N."""
        size = None if size is None else check_size(size)
        if isinstance(scene, (str, Path)):
            from glshade.io.studio import load_input

            loaded = load_input(scene, size)
            scene, size = loaded.scene, size or loaded.size
        size = tuple(size or self.default_size)
        return render_frame(self._renderer(size), scene, shading, dtype or self.default_dtype,
                            **options)

    def _renderer(self, size):
        if size not in self._renderers:
            self._renderers[size] = self._make(size)
        return self._renderers[size]

    def _make(self, size):
        if self.backend == "reference":
            return ReferenceRenderer(size)
        from glshade.gl.renderer import Renderer

        try:
            return Renderer(size=size)
        except EGLError as exc:
            raise EGLError(f"{exc}\n(no EGL here? run the suite with --glshade-backend "
                           "reference: the NumPy reference renders without GL)") from None

    def close(self) -> None:
        for r in self._renderers.values():
            r.close()
        self._renderers.clear()


class ReferenceRenderer:
    """The NumPy reference with the GL Renderer's ``render(scene, shading, **options)``."""

    def __init__(self, size):
        self.size = tuple(size)

    def render(self, scene, shading: str = "phong", **options):
        """``glshade.render`` on the reference backend (dtype "uint8": quantised by
        :meth:`Frame.to_uint8`, as the GL target quantises)."""
        from glshade.oneshot import render

        return render(scene, shading, self.size, backend="reference", **options)

    def close(self) -> None:
        """Nothing to free (no GL)."""

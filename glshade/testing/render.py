"""The session renderer of the pytest plugin: one backend, one GL context per image size."""
from __future__ import annotations

from pathlib import Path

from glshade.model.errors import EGLError

DEFAULT_SIZE = (256, 256)


def render_frame(renderer, scene, shading: str, **options):
    """The Frame a snapshot test compares: the float path (``Frame.color`` float32), which the
    baseline writer quantises.  The one place to switch to a quantised render path."""
    return renderer.render(scene, shading, **options)


class SnapshotRenderer:
    """``render(scene_or_path, shading="phong", size=None, **options) -> Frame`` on
    ``backend`` "gl" or "reference".  size None: the scene file's size, else ``default_size``.
    GL renderers are made on first use of a size and kept until :meth:`close`."""

    def __init__(self, backend: str = "gl", default_size=DEFAULT_SIZE):
        if backend not in ("gl", "reference"):
            raise ValueError(f"--glshade-backend: expected gl or reference, got {backend!r}")
        self.backend = backend
        self.default_size = tuple(default_size)
        self._renderers: dict[tuple[int, int], object] = {}

    def render(self, scene, shading: str = "phong", size=None, **options):
        """A Frame of ``scene`` (a :class:`glshade.Scene` or a scene file path)."""
        if isinstance(scene, (str, Path)):
            from glshade.io.scenefile import load_scene

            loaded = load_scene(scene)
            scene, size = loaded.scene, size or loaded.size
        size = tuple(size or self.default_size)
        return render_frame(self._renderer(size), scene, shading, **options)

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
        from glshade.reference.renderer import render_reference

        return render_reference(scene, shading, self.size, **options)

    def close(self) -> None:
        """Nothing to free (no GL)."""

"""``glshade.render``: one call, either backend."""
from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from glshade.model.validate import choice

if TYPE_CHECKING:
    from glshade.frame import Frame
    from glshade.model.scene import Scene

BACKENDS = ("gl", "reference")


def render(scene: Scene | str | Path, shading: str = "phong", size=None, backend: str = "gl",
           *, device: int | None = None, samples: int = 1, **options) -> Frame:
    """Render ``scene`` once: a :class:`Scene`, or a scene file path (``.toml`` / ``.json``,
    read with :func:`glshade.load_scene`).  size: (width, height); None means the scene file's
    ``size`` if it has one, else 512x512.  ``options`` (depth, cull, specialize,
    light_threshold) as for :meth:`Renderer.render`.  For many frames keep a
    :class:`Renderer`: this call creates and closes an EGL context each time it uses GL."""
    choice(backend, "backend", BACKENDS)
    if isinstance(scene, (str, Path)):
        from glshade.io.scenefile import load_scene

        loaded = load_scene(scene)
        scene, size = loaded.scene, size or loaded.size
    size = size or (512, 512)
    if backend == "reference":
        from glshade.reference.renderer import render_reference

        if samples != 1:
            choice(str(samples), "samples (the reference backend has no MSAA)", ("1",))
        return render_reference(scene, shading, size, **options)
    from glshade.gl.renderer import Renderer  # loads moderngl: only the GL backend needs it

    with Renderer(size=size, device=device, samples=samples) as renderer:
        return renderer.render(scene, shading, **options)

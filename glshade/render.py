"""``glshade.render``: one call, either backend."""
from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from glshade.model.validate import check_frame_dtype, check_size, choice

if TYPE_CHECKING:
    from glshade.frame import Frame
    from glshade.model.scene import Scene

BACKENDS = ("gl", "reference")


def render(scene: Scene | str | Path, shading: str = "phong", size=None, backend: str = "gl",
           *, device: int | None = None, samples: int = 1, **options) -> Frame:
    """Render ``scene`` once: a :class:`Scene`, a scene file path (``.toml`` / ``.json``,
    read with :func:`glshade.load_scene`) or a mesh file path (.obj, .stl, ...), shown in the
    same default studio as ``glshade render part.stl`` (glshade.io.studio: fitted camera, key
    and fill light, the "plastic" preset).  size: (width, height), or N for N x N; None means
    the scene file's ``size`` if it has one, else 512x512.  ``options`` (depth, cull, specialize,
    light_threshold, max_error, light_lists, dtype, srgb) as for :meth:`Renderer.render`
    (the reference backend renders float and, with dtype="uint8", quantises with
    :meth:`Frame.to_uint8`).  For many frames
    keep a :class:`Renderer`: this call creates and closes an EGL context each time it uses
    GL."""
    choice(backend, "backend", BACKENDS)
    size = None if size is None else check_size(size)
    if isinstance(scene, (str, Path)):
        from glshade.io.studio import load_input

        loaded = load_input(scene, size)      # a fitted camera frames this size
        scene, size = loaded.scene, size or loaded.size
    size = size or (512, 512)
    if backend == "reference":
        from glshade.reference.renderer import render_reference

        if samples != 1:
            choice(str(samples), "samples (the reference backend has no MSAA)", ("1",))
        dtype, srgb = options.pop("dtype", "float32"), options.pop("srgb", False)
        eight_bit = check_frame_dtype(dtype, srgb)
        frame = render_reference(scene, shading, size, **options)
        if eight_bit:
            frame.color, frame.srgb = frame.to_uint8(srgb), srgb
        return frame
    from glshade.gl.renderer import Renderer  # loads moderngl: only the GL backend needs it

    with Renderer(size=size, device=device, samples=samples) as renderer:
        return renderer.render(scene, shading, **options)

"""``glshade.render``: one call, either backend."""
from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from glshade.model.validate import check_size, choice
from glshade.plan.options import RenderOptions

if TYPE_CHECKING:
    from glshade.frame import Frame
    from glshade.model.scene import Scene
    from glshade.typing import SizeLike

BACKENDS = ("gl", "reference")


def render(scene: Scene | str | Path, shading: str = "phong", size: SizeLike | None = None,
           backend: str = "gl", *, device: int | None = None, samples: int = 1,
           preset: str | None = None, shininess: float | None = None,
           crease_angle: float | None = None, file_materials: bool = True,
           **options: Any) -> Frame:
    """Render ``scene`` once and return its :class:`Frame`.

    For many frames keep a :class:`Renderer`: this call creates and closes an EGL context
    each time it uses GL.

    Parameters
    ----------
    scene : Scene or path
        A :class:`Scene`, a scene file (``.toml`` / ``.json``, read with
        :func:`glshade.load_scene`) or a mesh file (.obj, .stl, ...), shown in the same default
        studio as ``glshade render part.stl`` (glshade.io.studio: fitted camera, key, fill
        and head light, the "plastic" preset).
    shading : str
        ``"phong"``, ``"gouraud"``, ``"flat"``, ``"auto"`` or ``"adaptive"``.
    size : (width, height), N or None
        In pixels (N means N x N); None means the scene file's ``size`` if it has one, else
        512x512.
    backend : {"gl", "reference"}
        GL on EGL, or the float64 NumPy reference (no MSAA: ``samples`` must be 1).
    device, samples :
        As for :class:`Renderer` (GL only).
    preset, shininess, crease_angle, file_materials :
        For a mesh file, as ``glshade render part.stl --preset gold --shininess 80
        --crease-angle 30 --no-file-materials``: the material preset everywhere (see
        :func:`glshade.preset`; default: the file's own materials, else "plastic"), its Phong
        exponent, the angle (degrees) above which edges stay sharp, and whether OBJ + MTL /
        glTF materials are used.  A SceneError for a scene file or a Scene, which name their
        own materials.
    **options :
        The other fields of :class:`glshade.RenderOptions` (depth, cull, specialize,
        light_threshold, max_error, light_lists, dtype, srgb), or ``options=RenderOptions(...)``.

    Returns
    -------
    Frame
        (H, W, 3) colour, (H, W) coverage and, with ``depth=True``, (H, W) eye-space depth.

    Raises
    ------
    SceneError
        An unknown backend, a bad size or option, ``samples`` other than 1 with the reference
        backend, or a scene file that cannot be read.
    """
    choice(backend, "backend", BACKENDS)
    size = None if size is None else check_size(size)
    given = options.pop("options", None)
    opts = RenderOptions.of(given, **({"shading": shading} if given is None else {}), **options)
    studio = (preset, shininess, crease_angle, file_materials)
    if isinstance(scene, (str, Path)):
        from glshade.io.studio import load_input

        loaded = load_input(scene, size, *studio)     # a fitted camera frames this size
        scene, size = loaded.scene, size or loaded.size
    elif studio != (None, None, None, True):
        from glshade.model.errors import SceneError

        raise SceneError("preset, shininess, crease_angle and file_materials apply to a mesh "
                         "file (gs.render('part.stl', preset='gold')); a Scene carries its own "
                         "materials: use gs.preset('gold') for a Mesh's material")
    size = size or (512, 512)
    if backend == "reference":
        from glshade.reference.renderer import render_reference

        if samples != 1:
            choice(str(samples), "samples (the reference backend has no MSAA)", ("1",))
        return render_reference(scene, size=size, options=opts)
    from glshade.gl.renderer import Renderer  # loads moderngl: only the GL backend needs it

    with Renderer(size=size, device=device, samples=samples) as renderer:
        return renderer.render(scene, options=opts)

"""``glshade study MESH|SCENE -o DIR`` and :func:`study`: how |Gouraud - Phong| shrinks as a mesh
is refined, for several shininess values, and what each configuration costs (docs/study.md).

Modules: :mod:`~glshade.study.refine` (subdivision levels), :mod:`~glshade.study.sweep` (the
cells), :mod:`~glshade.study.output` (tables and plots), :mod:`~glshade.study.command` (the
command).
"""
from __future__ import annotations

from pathlib import Path

from glshade.model.errors import RenderWarning, warn_at_caller
from glshade.study.sweep import LEVELS, SHININESS, SIZE, Row, Study

__all__ = ["LEVELS", "SHININESS", "SIZE", "Row", "Study", "study"]


def study(source, out=None, *, levels=LEVELS, shininess=SHININESS, subdivision="midpoint",
          size=SIZE, repeats: int = 3, reference: bool = True, srgb: bool = True,
          progress: bool = False, device: int | None = None, name: str | None = None) -> Study:
    """Run the study of ``source`` and, with ``out``, write it into that folder.

    source: a mesh file (in the default studio) or a scene file (path), a Scene, a Mesh (in
    the default studio), or a function level -> Scene or Mesh (a primitive's own levels, e.g.
    ``lambda n: gs.icosphere(n)``).  levels: subdivisions (``subdivision`` "midpoint" or
    "loop") of the source's meshes; shininess: the ns values (every mesh's material).
    size: (width, height) px.  out: study.csv, study.json, the two plots and cells/L*-ns*/
    (:mod:`glshade.study.output`).  name: for titles (default: the file's name).  Returns the
    :class:`Study`."""
    from glshade.study.sweep import run

    scene, default_name = as_scene(source, size)
    name = name or default_name
    images = None
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        images = out / "cells"
    result = run(scene, levels=levels, shininess=shininess, subdivision=subdivision, size=size,
                 repeats=repeats, reference=reference, images=images, srgb=srgb,
                 progress=progress, device=device, source=name)
    if out is not None:
        from glshade.study.output import write_plots, write_tables

        write_tables(result, out)
        try:
            write_plots(result, out, name)
        except ImportError as exc:   # the core install has no matplotlib: tables and images
            warn_at_caller(f"plots not drawn: {exc}", RenderWarning)   # are written anyway
    return result


def as_scene(source, size):
    """(Scene or function level -> Scene, name) of a :func:`study` source."""
    import os

    from glshade.model.mesh import Mesh
    from glshade.model.scene import Scene

    if isinstance(source, (str, os.PathLike)):
        from glshade.io.studio import load_input

        sf = load_input(source, tuple(size))
        return sf.scene, Path(source).name
    if isinstance(source, Scene):
        return source, "scene"
    if isinstance(source, Mesh):
        return studio(source, size), source.name
    if callable(source):
        frame = {}

        def level_scene(n):
            got = source(n)
            if isinstance(got, Scene):
                return got
            if "scene" not in frame:    # every level is seen by the first level's studio
                frame["scene"] = studio(got, size)
            return frame["scene"].replace(meshes=[got])
        return level_scene, getattr(source, "__name__", "levels")
    raise TypeError(f"study: source must be a mesh or scene file, a Scene, a Mesh or a "
                    f"function level -> Scene | Mesh, got {type(source).__name__}")


def studio(mesh, size):
    """A Scene of ``mesh`` in the default studio (fitted camera, key, fill and head light)."""
    from glshade.io.studio import AMBIENT, STUDIO_DIRECTION, studio_lights
    from glshade.model.camera import Camera
    from glshade.model.scene import Scene

    camera = Camera.fit([mesh], direction=STUDIO_DIRECTION, aspect=size[0] / size[1])
    return Scene(meshes=[mesh], camera=camera, lights=studio_lights(camera),
                 ambient=(AMBIENT,) * 3)

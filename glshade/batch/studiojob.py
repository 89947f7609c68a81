"""A batch job whose ``scene`` is a mesh file: the studio scene ``glshade render part.stl``
draws (:func:`glshade.io.studio.studio_scene`: the camera fitted at the job's size, key, fill
and head light, the file's materials or ``plastic``), with the line's ``material`` as the
preset when it names one.

Its :class:`~glshade.batch.manifest.Job` carries ``scene = {"studio": {"file": ..., "preset":
...}, "meshes": [{"file": ...}]}`` (the ``meshes`` entry only for the mesh file's hash, so a
changed file is refused like any other); :func:`studio_build` turns it into the Scene in the
worker, keeping the last few (mesh, size, preset) scenes, as the mesh cache keeps meshes.
"""
from __future__ import annotations

from collections import OrderedDict
from pathlib import Path

from glshade.io.scenemesh import MESH_FORMATS
from glshade.io.schema import fail

#: line keys a mesh-file job takes besides scene and output; ``material`` is a preset name
STUDIO_KEYS = ("shading", "size", "srgb", "bits", "material")
KEEP = 4     # studio scenes a worker keeps


def is_mesh_file(value) -> bool:
    """True when a line's ``scene`` value names a mesh file (by its extension)."""
    return isinstance(value, str) and Path(value).suffix.lower().lstrip(".") in MESH_FORMATS


def studio_data(rel: str, line: dict) -> dict:
    """The Job's scene data of mesh file ``rel`` (as the line writes it) for manifest line
    ``line`` (its parsed object); FieldError naming an override a mesh file cannot take."""
    for key in line:
        if key not in ("scene", "output") + STUDIO_KEYS:
            raise fail(key, f"overrides a scene file's {key}; the scene {rel!r} is a mesh file "
                            "shown in the default studio (as glshade render shows it), which "
                            f"takes {', '.join(STUDIO_KEYS)}: write a scene file that names "
                            f"the mesh to set {key}")
    preset = line.get("material")
    if preset is not None and not isinstance(preset, str):
        raise fail("material", f"a mesh file's studio takes a preset name (see glshade "
                               f"presets), got {preset!r}")
    return {"studio": {"file": rel, "preset": preset}, "meshes": [{"file": rel}]}


_built: OrderedDict = OrderedDict()


def studio_build(scene: dict, base: Path, size, digests: tuple):
    """The Scene of a mesh-file job's data ``scene`` at (width, height) ``size``: the studio,
    the same as ``glshade render FILE --size WxH [--preset P]`` draws."""
    from glshade.io.studio import studio_scene

    st = scene["studio"]
    key = (str(base), st["file"], st.get("preset"), tuple(size), tuple(digests))
    if key in _built:
        _built.move_to_end(key)
        return _built[key]
    built = studio_scene(Path(base) / st["file"], tuple(size), st.get("preset"))
    _built[key] = built
    while len(_built) > KEEP:
        _built.popitem(last=False)
    return built

"""A mesh file on its own becomes a scene: the default studio (fitted camera, key, fill and
head light, a preset material), so ``glshade render part.stl`` needs no scene file.

:func:`load_input` is what the commands call: scene files (.toml, .json) load as they are,
any mesh format :func:`glshade.load_mesh` reads gets the studio.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from glshade.io.confined import recording_reads
from glshade.io.meshfile import load_meshes
from glshade.io.scenefile import SceneFile, load_scene
from glshade.io.scenemesh import MESH_FORMATS
from glshade.model import presets
from glshade.model import validate as v
from glshade.model.camera import Camera
from glshade.model.errors import SceneError
from glshade.model.lights import DirectionalLight
from glshade.model.scene import Scene

SCENE_SUFFIXES = (".toml", ".json")
#: (width, height) of a mesh file's image when no size is given: glshade render, compare and
#: view (each panel) alike
STUDIO_SIZE = (512, 512)
STUDIO_PRESET = "plastic"
# degrees: a mesh file without normals of its own keeps edges sharper than this split, as
# modelling tools do (a cube stays a cube); --crease-angle 180 smooths every edge
STUDIO_CREASE_ANGLE = 60.0
#: eye -> target of the studio camera: a three-quarter view from the front, up and right
STUDIO_DIRECTION = (-0.5, -0.4, -1.0)
#: (right, up, toward the eye) of where each light comes from, in the camera's frame; intensity
#: (linear).  The key (upper left, in front) and the fill (right) light the form; the head
#: light, just above and left of the camera, puts a metal's highlight on the side it faces
#: (a metal preset is mostly specular: diffuse 0.4 of its colour).  Together they show a gold
#: sphere with the table's colour: the brightest tenth of its pixels averages sRGB
#: (188, 152, 56) against the table's (192, 155, 58) -- with the key 0.85 and fill 0.3 alone,
#: and ambient 0.15, it averaged (136, 109, 38), a dim olive (tests/io/test_studio_colour.py).
KEY = ((-0.6, 0.7, 0.8), 1.2)
FILL = ((0.9, 0.1, 0.5), 0.45)
HEAD = ((-0.1, 0.2, 1.0), 0.6)
#: the studio's ambient light (linear, each channel)
AMBIENT = 0.25


def load_input(path, size=None, preset: str | None = None, shininess: float | None = None,
               crease_angle: float | None = None, file_materials: bool = True) -> SceneFile:
    """A scene file, or a mesh file in :func:`studio_scene`; ``preset``, ``shininess``,
    ``crease_angle`` and ``file_materials`` apply to mesh files only. ``size`` (W, H) or
    None: the image a fitted camera frames (None: a scene file's own size, else square)."""
    path = Path(path)
    if path.suffix.lower() in SCENE_SUFFIXES:
        if (preset, shininess, crease_angle, file_materials) != (None, None, None, True):
            raise SceneError(f"{path}: --preset, --shininess, --crease-angle and "
                             "--no-file-materials apply to a mesh file (in Python: preset=, "
                             "shininess=, crease_angle=, file_materials=); a scene file names "
                             "its own materials and normals")
        return load_scene(path, size)
    if path.suffix.lower().lstrip(".") not in MESH_FORMATS:
        raise SceneError(f"{path}: unsupported file extension {path.suffix or '(none)'!r}; use "
                         f"a scene file (.toml, .json) or a mesh file "
                         f"({', '.join('.' + f for f in MESH_FORMATS)})")
    return studio_scene(path, size, preset, shininess, crease_angle, file_materials)


def studio_scene(path, size=None, preset: str | None = None, shininess: float | None = None,
                 crease_angle: float | None = None, file_materials: bool = True) -> SceneFile:
    """The mesh file at ``path`` with a fitted camera, a key, a fill and a head light
    (directional, so any scale works), and the file's own materials (OBJ + MTL, glTF; one mesh per
    material group) where it has them and ``file_materials`` is on; otherwise, or for the
    groups without one, material ``preset`` (default "plastic").  ``preset`` or ``shininess``
    given: that material everywhere (``shininess`` overriding the preset's)."""
    path = Path(path)
    name = v.choice(preset or STUDIO_PRESET, "--preset", tuple(presets.PRESETS))
    overrides = {}
    if shininess is not None:
        overrides["shininess"] = v.finite_float(shininess, "--shininess", minimum=0.0)
    chosen = presets.preset(name, **overrides)
    forced = chosen if (preset, shininess) != (None, None) else None
    with recording_reads() as referenced:   # an MTL, buffers, textures: inputs too
        meshes = load_meshes(path, forced, default=chosen, file_materials=file_materials,
                             crease_angle=crease_angle)
    if crease_angle is None:   # keep a box a box
        meshes = [m if m.normals_source == "given" else
                  m.replace(normals=None, crease_angle=STUDIO_CREASE_ANGLE) for m in meshes]
    aspect = 1.0 if size is None else size[0] / size[1]
    camera = Camera.fit(meshes, direction=STUDIO_DIRECTION, aspect=aspect)
    scene = Scene(meshes=meshes, camera=camera, lights=studio_lights(camera),
                  ambient=(AMBIENT,) * 3)
    return SceneFile(scene=scene, path=path, size=None,
                     inputs=(path.resolve(),) + tuple(p.resolve() for p in referenced))


def studio_lights(camera: Camera) -> list[DirectionalLight]:
    """The key (upper left, in front), fill (right) and head (beside the camera) lights of
    :data:`KEY`, :data:`FILL` and :data:`HEAD`, placed in ``camera``'s frame."""
    forward = np.subtract(camera.target, camera.eye)
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, camera.up)
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    lights = []
    for (r, u, back), strength in (KEY, FILL, HEAD):
        towards_light = r * right + u * up - back * forward
        lights.append(DirectionalLight(direction=tuple(-towards_light),
                                       intensity=(strength,) * 3))
    return lights

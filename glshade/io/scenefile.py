"""Scene files: TOML or JSON, one schema (README "Scene files"), read into a :class:`Scene`.

Errors name the file, the field path and the problem (``scene.toml: lights[1].kind: 'spott'
is not one of point, directional, spot``); syntax errors give line, column, the line and
what to fix (``scene.toml:3:7: TOML syntax error: Invalid value in `ambient =`; fix: ...``).
A scene file is data only: nothing in it runs code, and the only files read are the scene
file and the mesh files it names (a mesh's own references -- OBJ material libraries,
textures, external glTF buffers -- are refused).
"""
from __future__ import annotations

import json
import re
import sys
from dataclasses import dataclass, fields
from pathlib import Path

from glshade.io.confined import recording_reads
from glshade.io.json_hints import describe_json
from glshade.io.meshfile import similar_files
from glshade.io.scenemesh import (
    MATERIAL_KEYS,
    NORMALS_KEYS,
    build_mesh,
    material_files,
    mesh_keys,
)
from glshade.io.schema import FieldError, Table, fail, prefixed, unknown_keys
from glshade.io.toml_hints import describe
from glshade.model.camera import DEPTH_MODES, PROJECTIONS, Camera
from glshade.model.errors import SceneError
from glshade.model.lights import DirectionalLight, PointLight, SpotLight
from glshade.model.material import SPECULAR_MODELS
from glshade.model.scene import SHADING_CHOICES, Scene
from glshade.model.validate import check_size

if sys.version_info >= (3, 11):
    import tomllib
else:  # Python 3.10
    import tomli as tomllib

LIGHT_KINDS = {"point": PointLight, "directional": DirectionalLight, "spot": SpotLight}
TOP_KEYS = ("camera", "meshes", "lights", "ambient", "background", "specular_model",
            "two_sided", "size", "shading")
CAMERA_KEYS = tuple(f.name for f in fields(Camera))
FIT_KEYS = ("fit", "direction", "fov_y", "margin", "projection", "up", "depth")
CAMERA_CHOICES = {"projection": PROJECTIONS, "depth": DEPTH_MODES}
MAX_SCENE_BYTES = 16 << 20


class SceneFileError(SceneError):
    """A scene file that cannot be read; the message starts with the file name."""


@dataclass(frozen=True)
class SceneFile:
    """A loaded scene file.

    scene: the validated Scene.  path: the scene file.  inputs: the scene file and every mesh,
    texture and BRDF file it read, the files its mesh files refer to (an MTL, buffers,
    textures) included, resolved (commands never write over them).  size: the
    file's default image (width, height) in pixels, or None.  shading: the file's default
    shading (one of SHADING_CHOICES, e.g. "adaptive"), or None.
    """

    scene: Scene
    path: Path
    inputs: tuple[Path, ...]
    size: tuple[int, int] | None
    shading: str | None = None


def load_scene(path, size=None) -> SceneFile:
    """Read a ``.toml`` or ``.json`` scene file.

    Parameters
    ----------
    path : str or Path
        The scene file.
    size : (width, height) or None
        The image, in pixels, a fitted camera frames (default: the file's ``size``, else
        square).

    Returns
    -------
    SceneFile
        The validated ``scene``, the ``path``, the ``inputs`` (scene, mesh, texture and
        BRDF files read), the file's default ``size`` and ``shading``.

    Raises
    ------
    SceneFileError
        A file that cannot be read or is invalid; the message starts with the file name.
    """
    path = Path(path)
    data = parse_text(read_text(path), path)
    try:
        return build_scene(data, path, size=size)
    except SceneFileError:
        raise
    except SceneError as exc:
        raise SceneFileError(f"{path}: {exc}") from None


def read_text(path: Path) -> str:
    """The file's UTF-8 text; SceneFileError if it is missing, too large or not text."""
    if path.suffix.lower() not in (".toml", ".json"):
        raise SceneFileError(f"{path}: unsupported scene file extension "
                             f"{path.suffix or '(none)'!r}; use .toml or .json")
    if not path.is_file():
        raise SceneFileError(f"{path}: no such scene file{similar_files(path)}")
    if path.stat().st_size > MAX_SCENE_BYTES:
        raise SceneFileError(f"{path}: larger than {MAX_SCENE_BYTES >> 20} MiB; "
                             "put geometry in mesh files")
    raw = path.read_bytes()
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise SceneFileError(f"{path}: not UTF-8 text (byte {exc.start})") from None


def parse_text(text: str, path: Path) -> dict:
    """Parse TOML or JSON by the file's extension; syntax errors give FILE:LINE:COL."""
    if path.suffix.lower() == ".json":
        try:
            return json.loads(text, object_pairs_hook=no_duplicate_keys)
        except json.JSONDecodeError as exc:
            raise SceneFileError(f"{path}:{exc.lineno}:{exc.colno}: JSON syntax error: "
                                 f"{describe_json(exc)}") from None
        except DuplicateKeyError as exc:
            line, col = duplicate_key_at(text)
            raise SceneFileError(f"{path}:{line}:{col}: JSON: duplicate key {exc.args[0]!r} "
                                 "in the object that starts here; keep one") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        line, col, message = _toml_position(str(exc), text)
        raise SceneFileError(f"{path}:{line}:{col}: TOML syntax error: "
                             f"{describe(message, text, line)}") from None


class DuplicateKeyError(ValueError):
    """A JSON object names the same key twice (``args[0]`` is the key)."""


def no_duplicate_keys(pairs) -> dict:
    """``json.loads`` object hook: a dict, or DuplicateKeyError for a repeated key."""
    out = {}
    for key, value in pairs:
        if key in out:
            raise DuplicateKeyError(key)
        out[key] = value
    return out


def duplicate_key_at(text: str) -> tuple[int, int]:
    """(line, column), 1-based, of the ``{`` of the innermost JSON object in ``text`` that
    repeats a key -- found by parsing again with the pure-Python scanner, which lets each
    object's start be known (only after json.loads raised DuplicateKeyError); (1, 1) if
    none is found."""
    import json.decoder
    import json.scanner

    decoder = json.JSONDecoder(object_pairs_hook=no_duplicate_keys)
    found: list[int] = []

    def parse_object(s_and_end, *args):
        try:
            return json.decoder.JSONObject(s_and_end, *args)  # type: ignore[attr-defined]  # private in typeshed
        except DuplicateKeyError:
            if not found:            # the innermost object raises first
                found.append(s_and_end[1] - 1)
            raise

    decoder.parse_object = parse_object  # type: ignore[attr-defined]  # the scanner reads it
    decoder.scan_once = json.scanner.py_make_scanner(decoder)  # type: ignore[attr-defined]  # private in typeshed
    try:
        decoder.decode(text)
    except (DuplicateKeyError, ValueError):
        pass
    if not found:
        return 1, 1
    before = text[:found[0]]
    return before.count("\n") + 1, found[0] - (before.rfind("\n") + 1) + 1


def _toml_position(message: str, text: str) -> tuple[int, int, str]:
    """(line, column, message) from tomllib's "... (at line L, column C)" text."""
    m = re.search(r"\s*\(at line (\d+), column (\d+)\)$", message)
    if m:
        return int(m.group(1)), int(m.group(2)), message[:m.start()]
    m = re.search(r"\s*\(at end of document\)$", message)
    lines = text.split("\n")
    return len(lines), len(lines[-1]) + 1, message[:m.start()] if m else message


def build_scene(data, path: Path, build=build_mesh, size=None) -> SceneFile:
    """A SceneFile from parsed data; mesh paths resolve relative to ``path``'s folder.

    build(table, folder) -> (Mesh, mesh file or None) makes each mesh (a cache may stand in
    for :func:`glshade.io.scenemesh.build_mesh`, as ``glshade batch`` does).  size: the
    (W, H) a fitted camera frames when the caller knows it (a --size), else the file's."""
    if isinstance(data, dict):
        _check_keys(data)
    root = Table(data, "", TOP_KEYS)
    items = root.tables("meshes")
    if not items:
        raise fail("meshes", "the scene has no meshes; add at least one [[meshes]] table")
    # a mesh file with materials of its own builds one mesh per material group; what its
    # loader reads besides it (an MTL, buffers, textures) is an input too
    with recording_reads() as referenced:
        built = [(m, p) for item, p in (build(t, path.parent) for t in items)
                 for m in (item if isinstance(item, list) else [item])]
    lights = [_light(t) for t in root.tables("lights")]
    file_size = _size(root)
    camera = scene_camera(root, [m for m, _ in built], size or file_size)
    scene = Scene(meshes=[m for m, _ in built], lights=lights, camera=camera,
                  ambient=root.vec3("ambient", (0.2, 0.2, 0.2), broadcast=True),
                  background=root.vec3("background", (0.0, 0.0, 0.0), broadcast=True),
                  specular_model=root.choice("specular_model", SPECULAR_MODELS, "phong"),
                  two_sided=root.boolean("two_sided", False))
    inputs = (path.resolve(),) + tuple(p.resolve() for _, p in built if p is not None) + \
        tuple(p.resolve() for p in referenced) + \
        tuple(f for t in items for f in material_files(t, path.parent))
    return SceneFile(scene=scene, path=path, inputs=inputs, size=file_size,
                     shading=root.choice("shading", SHADING_CHOICES))


def _check_keys(data: dict) -> None:
    """Every unknown key in the file at once: one FieldError line for one, else a header
    line and one line per key (structure and values are checked after, one at a time)."""
    problems = key_problems(data)
    if len(problems) == 1:
        raise FieldError(problems[0])
    if problems:
        raise FieldError(f"{len(problems)} unknown keys (fix them all):\n  "
                         + "\n  ".join(problems))


def key_problems(data: dict) -> list[str]:
    """The unknown-key messages of the top level, camera, meshes (and their material and
    normals tables) and lights of parsed scene ``data``, in file order per table."""
    out = unknown_keys(data, "", TOP_KEYS)
    camera = data.get("camera")
    if isinstance(camera, dict):
        out += unknown_keys(camera, "camera", camera_keys(camera))
    for name, keys in (("meshes", mesh_keys), ("lights", light_keys)):
        items = data.get(name)
        for i, item in enumerate(items if isinstance(items, list) else []):
            if not isinstance(item, dict):
                continue
            path = f"{name}[{i}]"
            out += unknown_keys(item, path, keys(item))
            for key, allowed in (("material", MATERIAL_KEYS), ("normals", NORMALS_KEYS)):
                if name == "meshes" and isinstance(item.get(key), dict):
                    out += unknown_keys(item[key], f"{path}.{key}", allowed)
    return out


def camera_keys(camera: dict) -> tuple[str, ...]:
    """The keys of a ``[camera]`` table: a fitted camera's or an explicit look-at's."""
    return FIT_KEYS if camera.get("fit", False) is not False else CAMERA_KEYS + ("fit",)


def light_keys(light: dict) -> tuple[str, ...]:
    """The keys of a ``[[lights]]`` table: its kind's, or any light's if the kind is not
    (yet) known, so a typo is named before the kind is checked."""
    kind = light.get("kind")
    classes = [LIGHT_KINDS[kind]] if isinstance(kind, str) and kind in LIGHT_KINDS \
        else list(LIGHT_KINDS.values())
    return ("kind",) + tuple(dict.fromkeys(f.name for c in classes for f in fields(c)))


def _size(root: Table) -> tuple[int, int] | None:
    value = root.raw("size")
    if value is None:
        return None
    if isinstance(value, int) and not isinstance(value, bool):
        value = [value, value]      # one number N: N x N, as --size N
    if not isinstance(value, list) or len(value) != 2 or \
            not all(isinstance(x, int) and not isinstance(x, bool) for x in value):
        raise fail("size", f"expected [width, height] in pixels or one number N for N x N, "
                           f"got {value!r}")
    return check_size(value)


def _light(t: Table):
    t.only(light_keys(t.data))
    t.require("kind", f"one of {', '.join(LIGHT_KINDS)}")
    cls = LIGHT_KINDS[t.choice("kind", tuple(LIGHT_KINDS))]
    kwargs = {}
    for f in fields(cls):
        if not t.has(f.name):
            continue
        if isinstance(f.default, tuple):
            kwargs[f.name] = t.vec3(f.name, broadcast=f.name == "intensity")
        else:
            kwargs[f.name] = t.number(f.name, None)     # present: checked above
    with prefixed(t.path):
        return cls(**kwargs)


def scene_camera(root: Table, meshes, size) -> Camera:
    """``camera = "fit"``, no camera (the same), ``[camera] fit = true`` with optional
    direction / fov_y / margin / projection / up / depth, or an explicit look-at ``[camera]``."""
    raw = root.raw("camera")
    aspect = 1.0 if size is None else size[0] / size[1]
    if raw is None or raw == "fit":
        return Camera.fit(meshes, aspect=aspect)
    if isinstance(raw, str):
        raise fail("camera", f'expected "fit" or a table, got {raw!r}')
    if not isinstance(raw, dict) or raw.get("fit", False) is False:
        return _camera(root.table("camera", CAMERA_KEYS + ("fit",)))
    t = root.table("camera", camera_keys(raw))
    t.boolean("fit", True)           # a non-boolean fit is an error
    kwargs = {k: t.vec3(k) for k in ("direction", "up") if t.has(k)}
    kwargs.update({k: t.number(k, 0.0) for k in ("fov_y", "margin") if t.has(k)})
    for name, allowed in CAMERA_CHOICES.items():
        if t.has(name):
            kwargs[name] = t.choice(name, allowed)
    with prefixed("camera"):
        return Camera.fit(meshes, aspect=aspect, **kwargs)


def _camera(t: Table) -> Camera:
    kwargs = {}
    t.boolean("fit", False)
    for f in fields(Camera):
        if not t.has(f.name):
            continue
        if f.name in CAMERA_CHOICES:
            kwargs[f.name] = t.choice(f.name, CAMERA_CHOICES[f.name])
        elif isinstance(f.default, tuple):
            kwargs[f.name] = t.vec3(f.name)
        else:
            kwargs[f.name] = t.number(f.name, None)     # present: checked above
    return Camera(**kwargs)  # its messages already start with "camera."

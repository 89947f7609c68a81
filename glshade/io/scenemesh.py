"""One ``[[meshes]]`` table of a scene file -> a :class:`Mesh`: geometry (a mesh file or a
generated primitive), transform, material (presets) and the normals choice.

Mesh files are read as bytes and parsed by trimesh; the files a mesh refers to (its MTL, a
.gltf's buffers, the PNG / JPEG maps its materials name) are read from its own folder only
(glshade.io.confined).  A file with materials of its own builds one mesh per material group
(docs/assets.md).  A ``material`` table may name texture images itself (``diffuse_map =
"wood.png"``, relative to the scene file, like ``brdf``): :func:`material_files` lists the
files a table's material reads, so that commands never write over them and a batch's job
hash covers their bytes.
"""
from __future__ import annotations

import contextlib
import math
import re
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from glshade.io.brdffile import load_brdf_table
from glshade.io.meshfile import (
    lit_on_both_sides,
    maps_need_uvs,
    read_parts,
    read_trimesh,
    similar_files,
)
from glshade.io.schema import Table, checked, fail, prefixed
from glshade.model import presets, primitives
from glshade.model import validate as v
from glshade.model.errors import SceneError
from glshade.model.material import FRESNELS, MAP_FIELDS, MASKINGS, Material
from glshade.model.mesh import Mesh, MeshWarning
from glshade.model.texture import COLOR_SPACES, FILTERS, WRAPS, Texture
from glshade.plan.transforms import translation

MESH_FORMATS = ("obj", "ply", "stl", "off", "glb", "gltf")
NORMALS = ("file", "smooth", "faceted")
NORMALS_KEYS = ("smooth", "crease_angle")      # normals = { smooth = true, crease_angle = 30 }
COMMON_KEYS = ("name", "material", "normals", "translate", "rotate", "scale", "matrix")
MATERIAL_KEYS = ("preset", "color", "emissive", "ambient", "diffuse", "specular", "shininess",
                 "roughness", "ior", "fresnel",   # the last three: Cook-Torrance
                 "masking", "brdf") + MAP_FIELDS  # Cook-Torrance's G; a BRDF file; maps
MAP_KEYS = ("file", "wrap", "filter", "colorspace")  # diffuse_map = { file = "a.png", ... }
# the Material fields a brdf replaces (emissive and ambient still apply)
REPLACED_BY_BRDF = ("diffuse", "specular", "shininess", "roughness", "ior", "fresnel", "masking")
# primitive -> (function, {parameter: (kind, default, low, high)}); kind "int" or "positive"
PRIMITIVES: dict[str, tuple[Callable[..., Mesh], dict[str, tuple[Any, ...]]]] = {
    "icosphere": (primitives.icosphere, {"subdivisions": ("int", 3, 0, 7),
                                         "radius": ("positive", 1.0)}),
    "uv_sphere": (primitives.uv_sphere, {"segments": ("int", 32, 3, 1024),
                                         "rings": ("int", 16, 2, 512),
                                         "radius": ("positive", 1.0)}),
    "torus": (primitives.torus, {"major_radius": ("positive", 1.0),
                                 "minor_radius": ("positive", 0.35),
                                 "major_sections": ("int", 48, 3, 1024),
                                 "minor_sections": ("int", 24, 3, 1024)}),
    "cube": (primitives.cube, {"size": ("positive", 1.0)}),
    "plane": (primitives.plane, {"size": ("positive", 2.0), "divisions": ("int", 1, 1, 1024)}),
}


def mesh_keys(data: dict) -> tuple[str, ...]:
    """The keys a ``[[meshes]]`` table ``data`` may have: a mesh file's, a known primitive's
    or, before it is clear which (neither, both, a mistyped primitive), any mesh key -- so a
    typo (``flie``) is named before the file-or-primitive check."""
    file_keys = COMMON_KEYS + ("file", "vertex_colors", "file_materials")
    kind = data.get("primitive")
    if "file" in data and "primitive" not in data:
        return file_keys
    if "file" not in data and isinstance(kind, str) and kind in PRIMITIVES:
        return COMMON_KEYS + ("primitive",) + tuple(PRIMITIVES[kind][1])
    params = {p: None for _, ps in PRIMITIVES.values() for p in ps}
    return file_keys + ("primitive",) + tuple(params)


def build_mesh(t: Table, base: Path) -> tuple[Mesh | list[Mesh], Path | None]:
    """The Mesh of table ``t`` and the mesh file it read (None for a primitive); a list of
    meshes, one per material group, for a mesh file with materials of its own (OBJ + MTL,
    glTF) when the table names no ``material`` and ``file_materials`` is not false."""
    t.only(mesh_keys(t.data))
    if t.has("file") == t.has("primitive"):
        raise fail(t.path, "needs exactly one of file (a mesh file: "
                           f"{', '.join('.' + f for f in MESH_FORMATS)}) or primitive "
                           f"({', '.join(PRIMITIVES)})")
    if not t.has("file"):
        kind = t.choice("primitive", tuple(PRIMITIVES))
    material = material_from_table(t, base)
    model, model_key = _model_matrix(t)
    normals, crease = normals_choice(t)
    name = t.raw("name")
    if name is not None and not isinstance(name, str):
        raise fail(t.field("name"), f"expected a string, got {name!r}")
    with warnings.catch_warnings():
        if normals in ("smooth", "faceted"):  # rebuilt below; warn once, about the result
            warnings.simplefilter("ignore", MeshWarning)
        with prefixed(t.path), _renamed("model_matrix", model_key):
            if t.has("file"):
                path = _mesh_path(t, base)
                use_file = t.boolean("file_materials", True) and not t.has("material")
                parts = _read_parts(path, t.field("file")) if use_file else []
                if any(m is not None for _, m, _ in parts):
                    meshes = [_double(maps_need_uvs(Mesh.from_trimesh(
                        tm, mat or material, vertex_colors=t.boolean("vertex_colors", True),
                        model_matrix=model,
                        name=f"{name or path.stem}:{_group(tm)}"), path.name, _group(tm)),
                        double) for tm, mat, double in parts]
                    with prefixed(t.path):
                        return [_with_normals(m, normals, crease, t.field("normals"))
                                for m in meshes], path
                mesh = Mesh.from_trimesh(_read_trimesh(path, t.field("file")), material,
                                         vertex_colors=t.boolean("vertex_colors", True),
                                         model_matrix=model, name=name or path.stem)
            else:
                path = None
                mesh = _primitive(t, kind, material, model, name)
    check_map_uvs(mesh, t)
    with prefixed(t.path):
        return _with_normals(mesh, normals, crease, t.field("normals")), path


def check_map_uvs(mesh: Mesh, t: Table) -> None:
    """A SceneError naming the first map of mesh table ``t``'s material if ``mesh`` (built
    with it) has no texture coordinates to sample it with."""
    if mesh.uvs is not None or not mesh.material.maps or not isinstance(t.raw("material"), dict):
        return
    key = next(k for k in MAP_FIELDS if k in t.raw("material"))
    what = f"primitive {t.raw('primitive')!r}" if t.has("primitive") else \
        f"{Path(str(t.raw('file'))).name}"
    raise fail(f"{t.field('material')}.{key}", f"{what} has no texture coordinates to map it "
                                               "with; use a primitive that has them (plane, "
                                               "cube, uv_sphere, torus; icosphere has none), a "
                                               "mesh file with them (OBJ vt, glTF TEXCOORD_0), "
                                               "or drop the map")


def _primitive(t: Table, kind: str, material: Material, model, name) -> Mesh:
    make, params = PRIMITIVES[kind]
    kwargs: dict[str, Any] = {}
    for key, (ptype, default, *bounds) in params.items():
        if ptype == "int":
            kwargs[key] = t.integer(key, default, *bounds)
        else:
            kwargs[key] = t.number(key, default, minimum=0.0, strict_min=True)
    if name is not None:
        kwargs["name"] = name
    return make(material=material, model_matrix=model, **kwargs)


def _mesh_path(t: Table, base: Path) -> Path:
    rel = t.raw("file")
    field = t.field("file")
    if not isinstance(rel, str) or not rel:
        raise fail(field, f"expected a path (string), got {rel!r}")
    path = base / rel
    ext = path.suffix.lower().lstrip(".")
    if ext not in MESH_FORMATS:
        raise fail(field, f"unsupported mesh format {path.suffix or '(none)'!r}; use one of "
                          f"{', '.join('.' + f for f in MESH_FORMATS)}")
    if not path.is_file():
        raise fail(field, f"no such file: {path}{similar_files(path)}")
    return path


def _read_parts(path: Path, field: str):
    """:func:`glshade.io.meshfile.read_parts`; errors name the field."""
    try:
        return read_parts(path)
    except SceneError as exc:
        raise fail(field, str(exc)) from None


def _double(mesh: Mesh, double: bool) -> Mesh:
    """``mesh`` lit on both sides where its file material is double-sided (glTF)."""
    return lit_on_both_sides(mesh) if double else mesh


def _group(tm) -> str:
    """The material group name trimesh gave a part."""
    return getattr(getattr(tm.visual, "material", None), "name", None) or "default"


def _read_trimesh(path: Path, field: str):
    """Parse the mesh file with :func:`glshade.io.meshfile.read_trimesh`; errors name the field."""
    try:
        return read_trimesh(path)
    except SceneError as exc:
        raise fail(field, str(exc)) from None


@contextlib.contextmanager
def _renamed(old: str, new: str):
    """Rename a field in SceneErrors raised inside (``model_matrix`` -> ``scale``)."""
    try:
        yield
    except SceneError as exc:
        if not str(exc).startswith(old + ":"):
            raise
        raise SceneError(new + str(exc)[len(old):]) from None


def normals_choice(t: Table) -> tuple[str | None, float | None]:
    """``normals = "file" | "smooth" | "faceted"`` or ``{ smooth = true, crease_angle = 30 }``
    -> (choice, crease angle in degrees or None)."""
    if not isinstance(t.raw("normals"), dict):
        return t.choice("normals", NORMALS), None
    n = t.table("normals", NORMALS_KEYS)
    if not n.boolean("smooth", True):
        if n.has("crease_angle"):
            raise fail(n.field("crease_angle"), "needs smooth = true (faceted normals have "
                                                "no crease)")
        return "faceted", None
    if not n.has("crease_angle"):
        return "smooth", None
    return "smooth", n.number("crease_angle", 0.0, minimum=0.0, maximum=180.0)


def _with_normals(mesh: Mesh, choice: str | None, crease: float | None, field: str) -> Mesh:
    """Apply the ``normals`` choice: None keeps what the mesh has (given or area-weighted)."""
    if choice is None:
        return mesh
    if choice == "file":
        if mesh.normals_source != "given":
            raise fail(field, f"'file' but {mesh.name} has no vertex normals; "
                              "use smooth or faceted")
        return mesh
    keep: dict[str, Any] = dict(material=mesh.material, model_matrix=mesh.model_matrix,
                                name=mesh.name, notes=mesh.notes, two_sided=mesh.two_sided)
    if choice == "smooth":
        return Mesh(mesh.positions, mesh.faces, None, mesh.colors, crease_angle=crease, **keep)
    corners = mesh.faces.reshape(-1)
    colors = None if mesh.colors is None else mesh.colors[corners]
    return Mesh(mesh.positions[corners], np.arange(len(corners)).reshape(-1, 3),
                np.repeat(mesh.face_normals, 3, axis=0), colors, **keep)


def _model_matrix(t: Table) -> tuple[np.ndarray, str]:
    """(4, 4) object -> world and the key it came from: ``matrix`` (rows), or
    T(translate) @ Rz @ Ry @ Rx (rotate, degrees about the world axes, x first) @ S(scale)."""
    if t.has("matrix"):
        given = [k for k in ("translate", "rotate", "scale") if t.has(k)]
        if given:
            raise fail(t.field("matrix"), f"cannot be combined with {', '.join(given)}; "
                                          "use a matrix or translate / rotate / scale")
        return checked(v.float_array, t.raw("matrix"), t.field("matrix"), (4, 4)), "matrix"
    scale = t.vec3("scale", 1.0, broadcast=True)
    if any(s == 0 for s in scale):
        raise fail(t.field("scale"), f"must not be 0 in any component, got {scale}")
    rx, ry, rz = (math.radians(a) for a in t.vec3("rotate", (0.0, 0.0, 0.0)))
    m = translation(t.vec3("translate", (0.0, 0.0, 0.0)))
    m = m @ _axis_rotation(2, rz) @ _axis_rotation(1, ry) @ _axis_rotation(0, rx)
    return m @ np.diag(list(scale) + [1.0]), "scale"


def _axis_rotation(axis: int, angle: float) -> np.ndarray:
    """(4, 4) rotation by ``angle`` radians about world axis 0 (x), 1 (y) or 2 (z)."""
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    c, s = math.cos(angle), math.sin(angle)
    m = np.eye(4)
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


def material_from_table(t: Table, base: Path = Path(".")) -> Material:
    """A Material from ``material = "preset"`` or a table of preset, color and overrides;
    ``brdf`` names a BRDF file (glshade.io.brdffile), relative to ``base``."""
    value, field = t.raw("material"), t.field("material")
    if value is None:
        return Material()
    if isinstance(value, str):
        return presets.preset(checked(v.choice, value, field, tuple(presets.PRESETS)))
    m = Table(value, field, MATERIAL_KEYS)
    if m.has("brdf"):
        _no_replaced_keys(m)
    name = m.choice("preset", tuple(presets.PRESETS))
    colour = m.raw("color")
    if colour is not None and name is None:
        raise fail(m.field("color"), "needs a preset (metal, plastic or planet) to say how "
                                     "the colour is used")
    if isinstance(colour, str):
        colour = presets.COLOURS[checked(v.choice, colour, m.field("color"),
                                                 tuple(presets.COLOURS))]
    elif colour is not None:
        colour = m.vec3("color", nonnegative=True, broadcast=True)
    overrides = {k: m.vec3(k, nonnegative=True, broadcast=True)
                 for k in ("emissive", "ambient", "diffuse", "specular") if m.has(k)}
    if m.has("shininess"):
        overrides["shininess"] = m.number("shininess", 0.0, minimum=0.0)
    for key in ("roughness", "ior"):      # ranges checked by Material (prefixed below)
        if m.has(key):
            overrides[key] = m.number(key, 0.0)
    if m.has("fresnel"):
        overrides["fresnel"] = m.choice("fresnel", FRESNELS)
    if m.has("masking"):
        overrides["masking"] = m.choice("masking", MASKINGS)
    if m.has("brdf"):
        overrides["brdf"] = _brdf_file(m, base)
    for key in MAP_FIELDS:
        if m.has(key):
            overrides[key] = _map_file(m, key, base)
    if m.has("emissive_map") and not m.has("emissive"):   # the map is what is emitted
        overrides["emissive"] = (1.0, 1.0, 1.0)
    with prefixed(field):
        return presets.preset(name, colour, **overrides) if name else Material(**overrides)


def _no_replaced_keys(m: Table) -> None:
    """A material with ``brdf`` takes no key whose terms the BRDF replaces (Material's rule:
    only emissive and ambient still apply); name the first, with brdf."""
    for key in ("preset",) + REPLACED_BY_BRDF:
        if not m.has(key):
            continue
        if key == "preset":
            raise fail(m.path, "preset and brdf cannot be combined: brdf replaces the diffuse "
                               "and specular terms the preset sets, leaving only its ambient; "
                               "drop preset (set ambient or emissive if needed) or drop brdf")
        raise fail(m.field(key), f"has no effect with brdf (the BRDF replaces "
                                 f"{', '.join(REPLACED_BY_BRDF)}); drop {key} or drop brdf")


def _map_file(m: Table, key: str, base: Path) -> Texture:
    """The Texture material key ``key`` names: ``"wood.png"`` or ``{ file = "wood.png", wrap,
    filter, colorspace }``, the path relative to ``base``; colour maps sRGB and normal maps
    linear unless ``colorspace`` says otherwise; wrap "repeat", filter "bilinear"."""
    value = m.raw(key)
    if isinstance(value, dict):
        spec = m.table(key, MAP_KEYS)
        name, field = spec.raw("file"), spec.field("file")
    elif isinstance(value, str):
        spec, name, field = Table({}, m.field(key)), value, m.field(key)
    else:
        raise fail(m.field(key), f"expected the path of a PNG or JPEG image, or a table "
                                 f"{{ file, wrap, filter, colorspace }}, got {value!r}")
    if not isinstance(name, str) or not name:
        raise fail(field, "expected the path of a PNG or JPEG image (relative to the scene "
                          f"file), got {name!r}")
    path = _existing_file(name, base, field)
    options = Table({k: v.lower() if isinstance(v, str) else v for k, v in spec.data.items()},
                    spec.path)      # as Texture takes them: in any case
    colorspace = options.choice("colorspace", COLOR_SPACES,
                                "linear" if key == "normal_map" else "srgb")
    if key == "normal_map" and colorspace != "linear":
        raise fail(options.field("colorspace"), "a normal map holds vectors, not colours: it "
                                                "is read as linear; drop colorspace")
    wrap = options.choice("wrap", WRAPS, "repeat")
    filter_ = options.choice("filter", FILTERS, "bilinear")
    try:
        return Texture.from_file(path, colorspace=colorspace, wrap=wrap, filter=filter_)
    except SceneError as exc:
        raise fail(field, str(exc)) from None


def _relative(name: str, base: Path) -> Path:
    return Path(name) if Path(name).is_absolute() else base / name


def _existing_file(name: str, base: Path, field: str) -> Path:
    """The file ``name`` (relative to ``base``, or absolute) that a material key names;
    SceneError naming ``field`` for a URL, a folder or a file that is not there."""
    if re.match(r"^[A-Za-z][A-Za-z0-9+.-]*://", name):
        raise fail(field, f"{name}: URLs are not read; download the file and give its path "
                          "(relative to the scene file)")
    path = _relative(name, base)
    if path.is_dir():
        raise fail(field, f"{path} is a folder; give the path of a file in it")
    if not path.is_file():
        raise fail(field, f"no such file: {path}{similar_files(path)}")
    return path


def material_files(t: Table, base: Path) -> list[Path]:
    """The files mesh table ``t``'s material reads (its ``brdf`` and maps), resolved against
    ``base``, in key order; names that are not paths are left to the material's own errors."""
    material = t.raw("material")
    if not isinstance(material, dict):
        return []
    names = [material.get("brdf")]
    for key in MAP_FIELDS:
        value = material.get(key)
        names.append(value.get("file") if isinstance(value, dict) else value)
    return [_relative(n, base).resolve() for n in names if isinstance(n, str) and n]


def _brdf_file(m: Table, base: Path):
    """The BrdfTable of the file ``m.brdf`` names (a string path, relative to ``base``)."""
    name = m.raw("brdf")
    if not isinstance(name, str) or not name:
        raise fail(m.field("brdf"), f"expected the path of a BRDF file (.binary or .npz), got "
                                    f"{name!r}")
    path = _existing_file(name, base, m.field("brdf"))
    try:
        return load_brdf_table(path)
    except SceneError as exc:
        raise fail(m.field("brdf"), str(exc)) from None

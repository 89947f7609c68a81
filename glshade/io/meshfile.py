"""Mesh files: any format trimesh reads, parsed from the file's own bytes only."""
from __future__ import annotations

import io
import re
from pathlib import Path
from typing import Any

from glshade.io.confined import FolderResolver
from glshade.io.meshcheck import check_gltf, check_stl, obj_face_problem
from glshade.model.errors import SceneError, warn_at_caller
from glshade.model.material import Material
from glshade.model.mesh import Mesh, MeshWarning


def load_mesh(path, material: Material | None = None, **kwargs) -> Mesh:
    """Load any format trimesh reads (OBJ, PLY, STL, OFF, GLB, ...) into a :class:`Mesh`.

    Files it refers to are read from its own folder only (a ``.gltf``'s buffers, an OBJ's MTL
    files; nothing outside it).  One Mesh, without the file's materials or texture maps: use
    :func:`load_meshes` for those.  Vertices repeated per triangle (STL) are merged,
    so normals smooth.

    Parameters
    ----------
    path : str or Path
        The mesh file.
    material : Material or None
        None: ``Material()``.
    **kwargs
        Go to :meth:`Mesh.from_trimesh`: ``crease_angle=30`` (degrees) computes normals that
        stay split at sharper edges; ``vertex_colors``, ``model_matrix``, ``name`` (default: the
        file's stem).

    Returns
    -------
    Mesh

    Raises
    ------
    SceneError
        No such file (with the closest names in its folder), a file trimesh cannot read, or
        invalid geometry; the message starts with the path.
    """
    return _load_one(Path(path), material, material is None, **kwargs)


def _load_one(path: Path, material: Material | None, say_materials: bool, **kwargs) -> Mesh:
    """:func:`load_mesh`; with ``say_materials``, a file with materials of its own warns
    that they are not used (one MeshWarning naming :func:`load_meshes`)."""
    if not path.is_file():
        raise SceneError(f"{path}: no such mesh file{similar_files(path)}")
    try:
        tm, materials, _, _ = _read(path)
    except SceneError as exc:   # its message may start with the file's name: say it once
        raise SceneError(f"{path}: {str(exc).removeprefix(path.name + ': ')}") from None
    import trimesh

    if isinstance(tm, trimesh.Scene):
        tm = tm.to_mesh()
    if say_materials and materials:
        maps = sorted({k for m in materials.values() for k in m.maps})
        warn_at_caller(f"{path.name}: has {len(materials)} material(s) of its own"
                       f"{' with ' + ', '.join(maps) if maps else ''}; load_mesh makes one Mesh "
                       "with Material(): use gs.load_meshes(path) to keep them (one Mesh per "
                       "material), or pass material= to choose one", MeshWarning)
    kwargs.setdefault("name", path.stem)
    try:
        return Mesh.from_trimesh(tm, material=material, **kwargs)
    except SceneError as exc:  # NaN coordinates, faces past the vertices: say which file
        raise SceneError(f"{path}: {exc}") from None


def load_meshes(path, material: Material | None = None, *, file_materials: bool = True,
                default: Material | None = None, **kwargs) -> list[Mesh]:
    """The mesh file at ``path`` as one :class:`Mesh` per material group (per-draw materials),
    each with the Material its file material maps to (OBJ + MTL, glTF, texture maps included:
    :mod:`glshade.io.filematerials`, docs/assets.md) and named ``stem:material``.

    Parameters
    ----------
    path : str or Path
        The mesh file; the files it refers to are read from its own folder only.
    material : Material or None
        Given: one Mesh with it, as :func:`load_mesh` (the file's materials unused).
    file_materials : bool
        False: one Mesh, as :func:`load_mesh`, with ``default``.
    default : Material or None
        The material of groups whose file names none, and of files without materials
        (None: ``Material()``).
    **kwargs
        As for :func:`load_mesh` (``crease_angle``, ``vertex_colors``, ``model_matrix``,
        ``name``: the stem of the meshes' names).

    Returns
    -------
    list of Mesh
        One per material group (one for a file without materials); a group whose file
        material is glTF ``doubleSided`` is lit on both sides.

    Raises
    ------
    SceneError
        As :func:`load_mesh`.
    """
    path = Path(path)
    if material is not None or not file_materials:
        return [_load_one(path, material, False, **kwargs)]
    if not path.is_file():
        raise SceneError(f"{path}: no such mesh file{similar_files(path)}")
    try:
        read = _read(path)
    except SceneError as exc:
        raise SceneError(f"{path}: {str(exc).removeprefix(path.name + ': ')}") from None
    parts = _parts(*read)
    if not any(m is not None for _, m, _ in parts):   # one mesh, from what was read
        import trimesh

        tm = read[0].to_mesh() if isinstance(read[0], trimesh.Scene) else read[0]
        kwargs.setdefault("name", path.stem)
        try:
            return [Mesh.from_trimesh(tm, material=default, **kwargs)]
        except SceneError as exc:
            raise SceneError(f"{path}: {exc}") from None
    stem = kwargs.pop("name", None) or path.stem
    meshes = []
    for tm, mat, double in parts:
        group = getattr(getattr(tm.visual, "material", None), "name", None) or "default"
        try:
            mesh = Mesh.from_trimesh(tm, material=mat or default or Material(),
                                     name=f"{stem}:{group}", **kwargs)
        except SceneError as exc:
            raise SceneError(f"{path}: {exc}") from None
        mesh = maps_need_uvs(mesh, path.name, group)
        meshes.append(lit_on_both_sides(mesh) if double else mesh)
    return meshes


def maps_need_uvs(mesh: Mesh, file_name: str, group: str) -> Mesh:
    """``mesh``, or, where its file material has texture maps but its faces no texture
    coordinates (an OBJ without ``vt``), ``mesh`` untextured with one MeshWarning."""
    if not mesh.material.maps or mesh.uvs is not None:
        return mesh
    warn_at_caller(f"{file_name}: material {group!r} has {', '.join(mesh.material.maps)} but "
                   "its faces have no texture coordinates; drawn untextured", MeshWarning)
    return mesh.with_material(without_maps(mesh.material))


def without_maps(material: Material) -> Material:
    """``material`` with every texture map removed."""
    from dataclasses import replace

    none: dict[str, Any] = dict.fromkeys(material.maps)
    return replace(material, **none)


def lit_on_both_sides(mesh: Mesh) -> Mesh:
    """``mesh`` with ``two_sided=True``: the same validated arrays and normals (a new mesh;
    no re-validation, which would take its normals for given ones)."""
    return mesh.with_material(two_sided=True)


def similar_files(path: Path, limit: int = 3) -> str:
    """``"; did you mean 'ball.stl'?"`` naming up to ``limit`` files in ``path``'s folder
    whose stems are closest to its stem (difflib; ``ball.obj`` finds ``ball.stl``), or ""
    (none close, or no such folder)."""
    import difflib
    import itertools

    folder = path.parent
    try:   # a huge folder: look at its first 10,000 entries only
        names = [p.name for p in itertools.islice(folder.iterdir(), 10000) if p.is_file()]
    except OSError:
        return ""
    stems = sorted({Path(n).stem for n in names})   # names by stem: a shared suffix is no
    near = difflib.get_close_matches(path.stem, stems, n=limit, cutoff=0.75)   # likeness
    close = [n for stem in near for n in sorted(names) if Path(n).stem == stem][:limit]
    if not close:
        return ""
    quoted = [repr(n) for n in close]
    listed = quoted[0] if len(quoted) == 1 else ", ".join(quoted[:-1]) + " or " + quoted[-1]
    return f"; did you mean {listed}?"


def read_trimesh(path: Path):
    """The ``trimesh.Trimesh`` in the file at ``path``, parsed from its bytes; the files it
    refers to (a glTF's buffers, an OBJ's mtllib) are read from its own folder only
    (:class:`glshade.io.confined.FolderResolver`); each refusal warns in one line (or is the
    error, when the mesh could not be read without it), and unread textures warn once."""
    import trimesh

    tm, _, _, _ = _read(path)
    if isinstance(tm, trimesh.Scene):
        tm = tm.to_mesh()
    return tm


def read_parts(path: Path) -> list[tuple[Any, Material | None, bool]]:
    """The file's triangle meshes (``trimesh.Trimesh``, in world placement), one per material
    group, each with the glshade Material its file material maps to (None where the file
    names none: :mod:`glshade.io.filematerials`) and whether that material is double-sided
    (glTF ``doubleSided``)."""
    return _parts(*_read(path))


def _parts(tm, materials: dict[str, Material], double: set[str],
           transforms: dict[str, tuple] | None = None
           ) -> list[tuple[Any, Material | None, bool]]:
    """One (trimesh part, its Material or None, double-sided) per material group; the texture
    coordinates of a group whose MTL maps say ``-s`` / ``-o`` are transformed here (uv *
    scale + offset, as three.js and Blender apply them), once, in the part just read."""
    import numpy as np
    import trimesh

    pieces = [tm] if isinstance(tm, trimesh.Trimesh) else \
        [p for p in tm.dump(concatenate=False) if isinstance(p, trimesh.Trimesh) and len(p.faces)]
    parts: list[tuple[Any, Material | None, bool]] = []
    for part in pieces:
        name = getattr(getattr(part.visual, "material", None), "name", None)
        if isinstance(name, str):
            visual: Any = part.visual      # a TextureVisuals where it has uv
            uv = getattr(visual, "uv", None)
            if transforms and name in transforms and uv is not None:
                scale, offset = transforms[name]
                visual.uv = np.asarray(uv, np.float64) * scale + offset
            parts.append((part, materials.get(name), name in double))
        else:
            parts.append((part, None, False))
    return parts


def _read(path: Path):
    """(a trimesh.Trimesh or a Scene with geometry, {material name: Material} of the file's
    own materials, the names of its double-sided materials) -- see :func:`read_trimesh`."""
    import trimesh

    resolver = FolderResolver(path.parent, path.name)
    data, ext = path.read_bytes(), path.suffix.lower()[1:]
    problem = check_stl(data, path.name) if ext == "stl" else \
        check_gltf(data, path.name) if ext == "gltf" else None
    if problem:
        raise SceneError(problem)
    if ext in ("gltf", "glb"):   # materials found by index, named or not
        from glshade.io.filematerials import gltf_tagged

        tagged = gltf_tagged(data, ext)
    else:
        tagged = data
    try:
        # no force="mesh": trimesh 4.5+ routes that through a Scene and drops file normals;
        # images embedded in a GLB are decoded by trimesh: PIL refuses those over the texture
        # budget on their header (a decompression bomb), and glshade decodes its own copy
        with _pixel_budget():
            tm: Any = trimesh.load(io.BytesIO(tagged), file_type=ext, process=False,
                                   resolver=resolver)  # type: ignore[arg-type]  # duck-typed
    except Exception as exc:  # trimesh raises many types; name the file and the cause
        if resolver.refused:   # a buffer it needed was refused: that is the reason
            raise SceneError(resolver.refused[0].removeprefix(path.name + ": ")) from None
        raise SceneError(_read_error(exc, data, path.name, ext)) from None
    if isinstance(tm, trimesh.Scene) and not tm.geometry:
        tm = None
    if not isinstance(tm, (trimesh.Trimesh, trimesh.Scene)) or \
            (isinstance(tm, trimesh.Trimesh) and len(tm.faces) == 0):
        raise SceneError(f"{path.name}: contains no triangles")
    if isinstance(tm, trimesh.Trimesh):   # a Scene's parts come without the file's normals
        tm.metadata["file_normals"] = file_has_normals(data, ext)
    for line in dict.fromkeys(resolver.refused):   # trimesh may ask twice: warn once
        warn_at_caller(line, MeshWarning)
    double: set[str] = set()
    if ext in ("gltf", "glb"):
        from glshade.io.filematerials import gltf_document, gltf_double_sided

        double = gltf_double_sided(gltf_document(data, ext))
    materials, used, transforms = _file_materials(path.name, ext, data, resolver)
    unused = [name for name in dict.fromkeys(resolver.images) if name not in used]
    if unused:
        warn_at_caller(f"{path.name}: refers to {', '.join(unused)}; not read (no material "
                       "map uses it)", MeshWarning)
    return tm, materials, double, transforms


def _pixel_budget():
    """A context in which PIL refuses images over the texture pixel budget from their
    header (DecompressionBombWarning raised as an error)."""
    import contextlib
    import warnings

    from PIL import Image

    from glshade.io.filetextures import MAX_TEXTURE_PIXELS

    @contextlib.contextmanager
    def budget():
        before = Image.MAX_IMAGE_PIXELS
        Image.MAX_IMAGE_PIXELS = MAX_TEXTURE_PIXELS
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("error", Image.DecompressionBombWarning)
                yield
        finally:
            Image.MAX_IMAGE_PIXELS = before

    return budget()


_OBJ_FACE_WITH_NORMALS = re.compile(rb"^[ \t]*f[ \t]+[^\s/]*/[^\s/]*/-?\d", re.M)
_PLY_NORMAL_PROPERTY = re.compile(rb"^property[ \t]+\w+[ \t]+nx[ \t]*\r?$", re.M)


def file_has_normals(data: bytes, ext: str) -> bool:
    """Whether a mesh file's bytes give vertex normals that trimesh keeps on a single mesh:
    an OBJ whose faces reference ``vn`` normals (``f a/b/n`` or ``f a//n``), a PLY whose vertex
    element has an ``nx`` property; STL and OFF carry none (and a Scene's parts lose them)."""
    if ext == "obj":
        return bool(_OBJ_FACE_WITH_NORMALS.search(data))
    if ext == "ply":
        header = data[:data.find(b"end_header")] if b"end_header" in data else b""
        return bool(_PLY_NORMAL_PROPERTY.search(header))
    return False


def _file_materials(name: str, ext: str, data: bytes, resolver
                    ) -> tuple[dict[str, Material], set[str], dict[str, tuple]]:
    """({name: Material} of the MTL files the OBJ read, or of the glTF's materials, with
    their texture maps; the image references used; {name: (scale, offset)} of the MTL
    materials whose maps' ``-s`` / ``-o`` transform the texture coordinates); notes about
    what could not be used warn, one line each (a map that cannot be read is left out)."""
    from glshade.io.filematerials import (
        gltf_document,
        gltf_materials,
        gltf_pbr_factors,
        mtl_maps,
        parse_mtl,
        uv_transform,
    )
    from glshade.io.filetextures import (
        METALLIC_ROUGHNESS,
        decode_texture,
        glb_binary,
        gltf_image_bytes,
        gltf_texture_refs,
    )
    from glshade.io.gltfpbr import baked_pbr, needs_baking

    used: set[str] = set()
    if ext in ("gltf", "glb"):
        from urllib.parse import unquote

        from glshade.io.filetextures import gltf_image_uri

        doc = gltf_document(data, ext)
        out, pbr = gltf_materials(doc), gltf_pbr_factors(doc)
        binary = glb_binary(data) if ext == "glb" else None
        refs, notes = gltf_texture_refs(doc)
        decoded: dict[tuple, Any] = {}   # one Texture per image and sampling
        for line in notes:
            warn_at_caller(f"{name}: {line}", MeshWarning)
        if notes:   # a map that cannot be drawn was named: no second line about its image
            used.update(resolver.images)
        for mname, fields in refs.items():
            maps = {}
            for field, (index, colorspace, wrap, filt) in fields.items():
                uri = gltf_image_uri(doc, index)
                if uri is not None:   # read or refused below: either way, not "unused"
                    used.update((uri, unquote(uri)))
                key = (index, colorspace, wrap, filt)
                if key in decoded:    # the same image again (a metal's specular_map)
                    if decoded[key] is not None:
                        maps[field] = decoded[key]
                    continue
                decoded[key] = None
                try:
                    blob, ref = gltf_image_bytes(doc, index, binary, resolver.read_file)
                    maps[field] = decoded[key] = decode_texture(blob, ref, colorspace,
                                                                wrap=wrap, filter=filt)
                except SceneError as exc:
                    warn_at_caller(f"{name}: material {mname!r}: {field} not drawn ({exc})",
                                   MeshWarning)
            mr = maps.pop(METALLIC_ROUGHNESS, None)
            if mname in out and (maps or mr is not None):
                out[mname] = _with_maps(out[mname], maps)
                factors = pbr.get(mname)
                if factors is not None and needs_baking(maps.get("diffuse_map"), mr,
                                                        factors[1]):
                    out[mname] = baked_pbr(out[mname], maps.get("diffuse_map"), mr, factors)
        return out, used, {}
    out = {}
    transforms: dict[str, tuple] = {}
    mtl_files = []
    for ref, blob in list(resolver.blobs.items()):
        if ref.lower().endswith(".mtl"):
            mtl_files.append(ref)
            text = blob.decode("utf-8", "replace")
            found, notes = parse_mtl(text, ref)
            for mname, statements in mtl_maps(text).items():
                maps = {}
                for field, statement in statements.items():
                    used.update((statement.file, statement.text))
                    if statement.ignored:
                        notes.append(f"{ref}: material {mname!r}: {field} options "
                                     f"{statement.ignored} ignored (glshade applies -clamp "
                                     "and the u and v of -s and -o)")
                    try:
                        colorspace = "linear" if field == "normal_map" else "srgb"
                        maps[field] = decode_texture(resolver.read_file(statement.file),
                                                     statement.file, colorspace,
                                                     wrap=statement.wrap)
                    except SceneError as exc:
                        notes.append(f"{ref}: material {mname!r}: {field} not drawn ({exc})")
                if mname in found and maps:
                    found[mname] = _with_maps(found[mname], maps)
                    transform, note = uv_transform(
                        {f: m for f, m in statements.items() if f in maps})
                    if note:
                        notes.append(f"{ref}: material {mname!r}: {note}")
                    if transform is not None:
                        transforms[mname] = transform
            out.update(found)
            for line in notes:
                warn_at_caller(f"{name}: {line}", MeshWarning)
    if mtl_files:
        _warn_unknown_usemtl(name, data, out, mtl_files)
    return out, used, transforms


_USEMTL = re.compile(rb"^[ \t]*usemtl[ \t]+([^\r\n#]*?)[ \t]*\r?$", re.M)


def _warn_unknown_usemtl(name: str, data: bytes, materials: dict, mtl_files: list[str]
                         ) -> None:
    """One MeshWarning per ``usemtl`` of the OBJ ``data`` that names no material of the MTL
    files it read, or one when it has materials and no ``usemtl`` at all (those faces are
    drawn with the default material)."""
    from glshade.model.validate import did_you_mean

    names = dict.fromkeys(m.decode("utf-8", "replace") for m in _USEMTL.findall(data))
    if not names and materials:
        warn_at_caller(f"{name}: {', '.join(mtl_files)} defines "
                       f"{', '.join(map(repr, materials))} but no usemtl line uses it; drawn "
                       "with the default material", MeshWarning)
    for missing in [n for n in names if n and n not in materials]:
        defined = ", ".join(map(repr, materials)) or "none"
        warn_at_caller(f"{name}: usemtl {missing!r}: no such material in "
                       f"{', '.join(mtl_files)} (it defines {defined})"
                       f"{did_you_mean(missing, materials)}; drawn with the default material",
                       MeshWarning)


def _with_maps(material: Material, maps: dict[str, Any]) -> Material:
    from dataclasses import replace

    return replace(material, **maps)


def _read_error(exc: Exception, data: bytes, name: str, ext: str) -> str:
    """Why trimesh failed on file ``name``, in the file's terms where that can be found."""
    problem = obj_face_problem(data, name) if ext == "obj" else None
    if problem:
        return problem
    if isinstance(exc, ImportError):   # trimesh's optional encoding detector: never the cause
        return (f"{name} is not readable as .{ext} text (not UTF-8); check that the file "
                f"is complete and really is a .{ext}")
    return f"trimesh could not read {name} ({type(exc).__name__}: {exc})"

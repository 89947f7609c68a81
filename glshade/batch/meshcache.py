"""Meshes built once per process: a cache standing in for :func:`glshade.io.scenemesh.build_mesh`.

``glshade batch`` renders thousands of jobs that share a few meshes.  Geometry (mesh file or
generated primitive, transform, normals, file materials) is keyed by the mesh table without its
material, the folder it resolves against and the mesh file's fingerprint
(:func:`mesh_fingerprint`: the SHA-256 of its bytes and of every file its loader read -- an
OBJ's MTL, a glTF's buffers, textures -- as glshade.io.confined records them), so a file or a
file it refers to edited between two jobs is read again and an unchanged one never is; the job
hash holds the same fingerprint, so such an edit re-renders the job.  A material is then put
on a shallow copy of the cached geometry (arrays shared, nothing recomputed); each
(geometry, material) pair is kept too, so a renderer's GPU buffers, cached per Mesh object,
stay uploaded.
"""
from __future__ import annotations

import functools
import hashlib
import json
import os
import warnings
from collections import OrderedDict
from pathlib import Path
from typing import Any

from glshade.io.confined import recording_reads
from glshade.io.scenemesh import (
    build_mesh,
    check_map_uvs,
    material_files,
    material_from_table,
)
from glshade.io.schema import Table
from glshade.model.mesh import Mesh

_DIGESTS: dict[tuple, str] = {}
#: (absolute mesh file path, SHA-256 of its bytes) -> the files its loader read besides it
_REFERENCED: dict[tuple[str, str], tuple[str, ...]] = {}


def canonical(value) -> str:
    """Compact JSON with sorted keys: equal data gives equal text (and so equal hashes)."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), ensure_ascii=False,
                      default=str)


def file_digest(path) -> str:
    """SHA-256 (hex) of a file's bytes, cached per (path, size, mtime in ns)."""
    path = os.path.abspath(path)
    st = os.stat(path)
    key = (path, st.st_size, st.st_mtime_ns)
    digest = _DIGESTS.get(key)
    if digest is None:
        h = hashlib.sha256()
        with open(path, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                h.update(block)
        digest = _DIGESTS[key] = h.hexdigest()
    return digest


@functools.lru_cache(maxsize=256)
def _resolved(folder) -> str:
    return str(Path(folder).resolve())


def referenced_files(path) -> tuple[str, ...]:
    """Absolute paths of the files the loader of mesh file ``path`` reads besides it (an MTL,
    a glTF's buffers, textures), sorted: as recorded when this process built it, else found
    by reading it now (a file that does not load refers to nothing)."""
    key = (os.path.abspath(path), file_digest(path))
    if key not in _REFERENCED:
        from glshade.io.meshfile import read_parts
        from glshade.model.errors import SceneError

        with recording_reads() as opened, warnings.catch_warnings():
            warnings.simplefilter("ignore")   # the build reports them, once
            try:
                read_parts(Path(path))
            except SceneError:
                pass
        _remember(path, key[1], opened)
    return _REFERENCED[key]


def _remember(path, digest: str, opened) -> None:
    _REFERENCED[(os.path.abspath(path), digest)] = tuple(sorted({str(p) for p in opened}))


def mesh_fingerprint(path) -> str:
    """SHA-256 (hex) of mesh file ``path`` and every file its loader reads
    (:func:`referenced_files`, each named relative to the mesh's folder; a missing one counts
    as missing); a file that refers to nothing keeps the SHA-256 of its own bytes."""
    digest = file_digest(path)
    refs = referenced_files(path)
    if not refs:
        return digest
    h = hashlib.sha256(digest.encode())
    folder = os.path.dirname(os.path.abspath(path))
    for ref in refs:
        state = file_digest(ref) if os.path.isfile(ref) else "missing"
        h.update(f"\0{os.path.relpath(ref, folder)}\0{state}".encode())
    return h.hexdigest()


def mesh_digests(scene: dict, base: Path) -> tuple:
    """Per entry of ``scene["meshes"]``: the :func:`mesh_fingerprint` of its mesh file, or
    None (a primitive, or a file that is not there -- validation reports that)."""
    out = []
    for item in scene.get("meshes", []) if isinstance(scene, dict) else []:
        rel = item.get("file") if isinstance(item, dict) else None
        path = Path(base) / rel if isinstance(rel, str) and rel else None
        out.append(mesh_fingerprint(path) if path is not None and path.is_file() else None)
    return tuple(out)


def material_digests(scene: dict, base: Path) -> tuple[tuple[str, str], ...]:
    """(absolute path, SHA-256 hex) of every texture and BRDF file the material tables of
    ``scene["meshes"]`` name (:func:`glshade.io.scenemesh.material_files`), sorted, each
    once; a file that is not there is left out (validation reports it)."""
    files = {str(f) for item in scene.get("meshes", []) if isinstance(scene, dict)
             and isinstance(item, dict) for f in material_files(Table(item, ""), Path(base))}
    return tuple((f, file_digest(f)) for f in sorted(files) if os.path.isfile(f))


def referenced_inputs(scene: dict, base: Path) -> tuple[Path, ...]:
    """The files the mesh files of ``scene["meshes"]`` refer to (:func:`referenced_files`:
    an MTL, buffers, textures), resolved: a job's inputs, whether or not this process's
    cache built the mesh for this line."""
    out: list[Path] = []
    for item in scene.get("meshes", []) if isinstance(scene, dict) else []:
        rel = item.get("file") if isinstance(item, dict) else None
        path = Path(base) / rel if isinstance(rel, str) and rel else None
        if path is not None and path.is_file():
            out += [Path(r).resolve() for r in referenced_files(path)]
    return tuple(out)


def files_read(scene: dict, base: Path, mesh_files: tuple) -> list[tuple[str, str]]:
    """(absolute path, SHA-256 hex of its bytes) of every file a job of ``scene`` reads: its
    mesh files (``mesh_files``: their :func:`mesh_digests`, None for primitives), the files
    those refer to (an MTL, buffers, textures) and its material files -- what a worker of
    another machine must have, byte for byte."""
    out = []
    for item, digest in zip(scene.get("meshes", []), mesh_files, strict=True):
        if digest:
            path = os.path.abspath(Path(base) / item["file"])
            out += [(f, file_digest(f)) for f in (path, *referenced_files(path))
                    if os.path.isfile(f)]
    return out + list(material_digests(scene, base))


class MeshCache:
    """A ``build(table, folder) -> (Mesh, mesh file or None)`` for
    :func:`glshade.io.scenefile.build_scene` that keeps at most ``limit`` geometries and
    ``limit`` dressed (geometry + material) meshes, least recently used dropped first.

    ``loads`` counts geometries actually built (mesh files parsed or primitives generated).
    """

    def __init__(self, limit: int = 32):
        self.limit = limit
        self.loads = 0
        self._geometry: OrderedDict = OrderedDict()
        self._dressed: OrderedDict = OrderedDict()

    def build(self, t: Table, base: Path) -> tuple[Mesh | list[Mesh], Path | None]:
        data = dict(t.data)
        material = data.pop("material", None)
        if material is not None and "file" in data:   # it replaces the file's own materials:
            data["file_materials"] = False             # one mesh to dress
        file = None
        if isinstance(data.get("file"), str) and (Path(base) / data["file"]).is_file():
            file = Path(base) / data["file"]
        # a file this process has not built yet is built (recording what it reads) before
        # its fingerprint is taken: one parse, not two
        known = file is None or (os.path.abspath(file), file_digest(file)) in _REFERENCED
        key = (_resolved(base), canonical(data), mesh_fingerprint(file) if known and file
               else None)
        geometry: Any = self._get(self._geometry, key) if known else None
        if geometry is None:
            digest = file_digest(file) if file is not None else ""
            with recording_reads() as opened:
                geometry = build_mesh(Table(data, t.path), base)
            if file is not None:
                _remember(file, digest, opened)
                key = (_resolved(base), canonical(data), mesh_fingerprint(file))
            self.loads += 1
            self._put(self._geometry, key, geometry)
        dressed_key = (key, canonical(material))
        dressed = self._get(self._dressed, dressed_key)
        if dressed is None:
            mesh, path = geometry
            if material is not None:
                # the same read-only arrays, bit for bit, with this material (a new identity)
                mesh = mesh.with_material(
                    material_from_table(Table({"material": material}, t.path), base))
                check_map_uvs(mesh, t)
            dressed = (mesh, path)
            self._put(self._dressed, dressed_key, dressed)
        return dressed

    def _get(self, table: OrderedDict, key):
        value = table.get(key)
        if value is not None:
            table.move_to_end(key)
        return value

    def _put(self, table: OrderedDict, key, value) -> None:
        table[key] = value
        while len(table) > self.limit:
            table.popitem(last=False)

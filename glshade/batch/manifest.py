"""Batch job manifests: JSON Lines, one job per line, validated whole before anything renders.

A line is an object: ``scene`` (a scene file, relative to the manifest's folder, an inline
scene table, or a mesh file -- .stl, .obj, ... -- drawn in the studio of ``glshade render
part.stl``, :mod:`glshade.batch.studiojob`, which takes ``material`` as a preset name and no
other override), ``output`` (``.png`` or ``.npy``, relative to the manifest's folder; missing
folders are created) and optional overrides: ``camera`` (keys merged into the scene's camera),
``lights`` (replace the scene's), ``material`` (a preset name or table, for every mesh),
``ambient``, ``background``, ``shading`` (flat, gouraud, phong, auto, adaptive;
default phong), ``size``
([width, height]; default the scene's, else 512x512), ``srgb`` (default true, or
the command's --srgb / --linear) and ``bits`` (8 or 16).

Errors give the manifest line (``jobs.jsonl:3: camera.fov_y: ...``); every line is checked
and the errors are reported together.  Each job gets a hash of everything that decides its
pixels: the merged scene data, the bytes of its mesh files, the render options and the
glshade version (the resume check of ``glshade batch``).
"""
from __future__ import annotations

import hashlib
import json
import os
import re
import warnings
from dataclasses import dataclass, replace
from pathlib import Path

from glshade.batch.jobwarnings import CATEGORIES
from glshade.batch.meshcache import (
    MeshCache,
    canonical,
    material_digests,
    mesh_digests,
    referenced_inputs,
)
from glshade.batch.studiojob import is_mesh_file, studio_build, studio_data
from glshade.io.scenefile import (
    DuplicateKeyError,
    build_scene,
    duplicate_key_at,
    no_duplicate_keys,
    parse_text,
    read_text,
)
from glshade.io.schema import Table, fail
from glshade.model.errors import GlshadeError, SceneError
from glshade.model.limits import DEFAULT_LIMITS, Limits
from glshade.model.material import MAP_FIELDS
from glshade.model.scene import SHADING_CHOICES
from glshade.model.validate import check_size

OVERRIDES = ("camera", "lights", "material", "ambient", "background")
LINE_KEYS = ("scene", "output", "shading", "size", "srgb", "bits") + OVERRIDES
OUTPUT_SUFFIXES = (".png", ".npy")
MAX_REPORTED = 20


class ManifestError(GlshadeError):
    """An invalid manifest; ``errors`` lists every problem as ``FILE:LINE: message``."""

    def __init__(self, errors: list[str]):
        self.errors = errors
        more = len(errors) - MAX_REPORTED
        text = "\n  ".join(errors[:MAX_REPORTED]) + (f"\n  ... and {more} more" if more > 0
                                                     else "")
        super().__init__(f"{len(errors)} invalid job line(s); nothing was rendered:\n  {text}"
                         if len(errors) > 1 else errors[0])


@dataclass(frozen=True)
class Job:
    """One fully resolved job (picklable; what a worker needs and nothing more).

    line: 1-based manifest line.  output: absolute image path.  scene: the merged scene data
    (parsed TOML / JSON).  base: absolute folder that mesh paths resolve against.
    mesh_files: SHA-256 per mesh (None for primitives).  material_files: (absolute path,
    SHA-256) of each texture and BRDF file the scene's material tables name.  size: (width,
    height) in pixels.
    hash: SHA-256 hex of the resolved job (see :func:`job_hash`).  warnings: the
    ``Category: message`` of each MeshWarning / RenderWarning its scene raised when the
    manifest was checked (its meshes' too, when another line built them first): under
    ``--strict`` such a job fails without rendering, and the rest go on.
    """

    line: int
    output: str
    scene: dict
    base: str
    mesh_files: tuple[str | None, ...]
    shading: str
    size: tuple[int, int]
    srgb: bool
    bits: int
    hash: str
    warnings: tuple[str, ...] = ()
    material_files: tuple[tuple[str, str], ...] = ()


def job_hash(scene: dict, mesh_files: tuple, shading: str, size, srgb: bool, bits: int,
             suffix: str, material_files: tuple = ()) -> str:
    """SHA-256 hex of a resolved job: scene data, mesh file hashes, material (texture and
    BRDF) file hashes, options, glshade version."""
    from glshade.version import __version__

    payload = {"glshade": __version__, "scene": scene, "mesh_files": list(mesh_files),
               "shading": shading, "size": list(size), "srgb": srgb, "bits": bits,
               "format": suffix}
    if material_files:  # absent, a job hashes as it did before scene files named maps
        payload["material_files"] = [[os.path.basename(f), d] for f, d in material_files]
    return hashlib.sha256(canonical(payload).encode()).hexdigest()


def load_manifest(path, limits: Limits = DEFAULT_LIMITS, srgb: bool = True,
                  strict: bool = False) -> list[Job]:
    """Every job of the manifest at ``path``; ManifestError listing each bad line, a size
    over ``limits.max_pixels`` and a scene over ``limits.max_triangles`` included. ``srgb``:
    the PNG encoding of lines that do not set ``srgb`` (sRGB unless the command says
    --linear: batch images are for looking at; ``.npy`` outputs are always linear).

    A MeshWarning or RenderWarning the check raises is recorded in the ``warnings`` of every
    job whose scene it concerns (:class:`Job`); without ``strict`` it is also warned once
    here, as before.  Never an error: ``--strict`` fails those jobs only."""
    path = Path(path)
    if not path.is_file():
        raise ManifestError([f"{path}: no such manifest file"])
    resolver = _Resolver(path, limits, srgb)
    jobs, errors = [], []
    seen: dict[str, int] = {}
    # JSON Lines ends lines at "\n" only: a string may hold U+2028 or \x0c, which
    # str.splitlines would take for line breaks, and a lone "\r" is no break either
    with open(path, encoding="utf-8", newline="") as f:
        text = f.read()
    for n, line in enumerate(text.split("\n"), 1):
        line = line.removesuffix("\r")
        if not line.strip():
            continue
        try:
            job = resolver.job(n, line)
        except SceneError as exc:
            errors.append(_located(path, n, str(exc)))
            continue
        key = os.path.normcase(job.output)
        if key in seen:
            errors.append(f"{path}:{n}: output: {job.output} is also the output of line "
                          f"{seen[key]}; each job needs its own file")
            continue
        seen[key] = n
        jobs.append(job)
    if errors:
        raise ManifestError(errors)
    if not jobs:
        raise ManifestError([f"{path}: no jobs (one JSON object per line)"])
    if not strict:
        for category, message in resolver.raised.values():
            warnings.warn(message, category, stacklevel=2)
    return jobs


def _located(path: Path, n: int, message: str) -> str:
    """``FILE:LINE: message``; a JSON syntax error keeps its column (``FILE:LINE:COL:``)."""
    m = re.match(r"^(\d+):(\d+): (JSON syntax error: .*)$", message, re.S)
    return f"{path}:{n}:{m.group(2)}: {m.group(3)}" if m else f"{path}:{n}: {message}"


class _Resolver:
    """Turns manifest lines into Jobs; scene files are parsed once, meshes built once."""

    def __init__(self, manifest: Path, limits: Limits = DEFAULT_LIMITS, srgb: bool = True):
        self.manifest, self.limits, self.srgb = manifest, limits, srgb
        self.folder = manifest.parent.resolve()
        self.meshes = MeshCache()
        self._scenes: dict[Path, dict] = {}
        # id of a built mesh (or list of meshes) -> (it, the warnings its build raised)
        self._mesh_warnings: dict[int, tuple[object, list[str]]] = {}
        self._job_warnings: list[str] = []
        #: "Category: message" -> (category, message) of every warning the check raised
        self.raised: dict[str, tuple[type, str]] = {}

    def _record(self, caught) -> list[str]:
        out = []
        for w in caught:
            if issubclass(w.category, CATEGORIES):
                text = f"{w.category.__name__}: {w.message}"
                self.raised.setdefault(text, (w.category, str(w.message)))
                out.append(text)
        return out

    def _build(self, t: Table, base: Path):
        """:meth:`MeshCache.build`, noting the warnings a mesh's build raised against every
        job that uses it (a cached mesh raises nothing the second time)."""
        with warnings.catch_warnings(record=True) as caught:
            for category in CATEGORIES:
                warnings.simplefilter("always", category)
            built = self.meshes.build(t, base)
        entry = self._mesh_warnings.setdefault(id(built[0]), (built[0], []))
        entry[1].extend(m for m in self._record(caught) if m not in entry[1])
        self._job_warnings.extend(entry[1])
        return built

    def job(self, n: int, line: str) -> Job:
        """The Job of manifest line ``n``, with the warnings its check raised."""
        self._job_warnings = []
        with warnings.catch_warnings(record=True) as caught:
            for category in CATEGORIES:
                warnings.simplefilter("always", category)
            job = self._job(n, line)
        said = tuple(dict.fromkeys(self._job_warnings + self._record(caught)))
        return replace(job, warnings=said) if said else job

    def _job(self, n: int, line: str) -> Job:
        t = Table(_parse_line(line), "", LINE_KEYS)
        t.require("scene", "a scene file (.toml or .json) or an inline scene table")
        t.require("output", "the image to write (.png or .npy)")
        if is_mesh_file(t.raw("scene")):
            return self._studio_job(n, t)
        data, scene_path, label = self._scene(t.raw("scene"))
        merged = merge_overrides(data, t, self.folder, scene_path.parent)
        shading = t.choice("shading", SHADING_CHOICES, "phong")
        srgb = t.boolean("srgb", self.srgb)
        bits = t.raw("bits", 8)
        if bits not in (8, 16) or isinstance(bits, bool):
            raise fail("bits", f"must be 8 or 16, got {bits!r}")
        try:
            sf = build_scene(merged, scene_path, build=self._build)
        except SceneError as exc:
            raise SceneError(_blame(str(exc), t, label)) from None
        size = _line_size(t)
        field = "size" if size else f"{label}size"
        size = self.limits.check_size(size or sf.size or (512, 512), field)
        self.limits.check_triangles(sum(m.triangle_count for m in sf.scene.meshes),
                                    f"{label}meshes")
        base = scene_path.parent.resolve()
        output = self._output(t, sf.inputs + referenced_inputs(merged, base)
                              + (self.manifest.resolve(),))
        digests, materials = mesh_digests(merged, base), material_digests(merged, base)
        return Job(line=n, output=str(output), scene=merged, base=str(base), mesh_files=digests,
                   shading=shading, size=size, srgb=srgb, bits=bits, material_files=materials,
                   hash=job_hash(merged, digests, shading, size, srgb, bits, output.suffix,
                                 materials))

    def _studio_job(self, n: int, t: Table) -> Job:
        """A line whose scene is a mesh file: the studio of ``glshade render FILE``."""
        from glshade.io.studio import STUDIO_SIZE

        rel = t.raw("scene")
        data = studio_data(rel, t.data)
        shading = t.choice("shading", SHADING_CHOICES, "phong")
        srgb = t.boolean("srgb", self.srgb)
        bits = t.raw("bits", 8)
        if bits not in (8, 16) or isinstance(bits, bool):
            raise fail("bits", f"must be 8 or 16, got {bits!r}")
        size = self.limits.check_size(_line_size(t) or STUDIO_SIZE, "size")
        digests = mesh_digests(data, self.folder)
        try:
            with warnings.catch_warnings(record=True) as caught:
                for category in CATEGORIES:
                    warnings.simplefilter("always", category)
                sf = studio_build(data, self.folder, size, digests)
        except SceneError as exc:
            raise SceneError(f"scene: {exc}") from None
        entry = self._mesh_warnings.setdefault(id(sf), (sf, []))   # built once, said each line
        entry[1].extend(m for m in self._record(caught) if m not in entry[1])
        self._job_warnings.extend(entry[1])
        self.limits.check_triangles(sum(m.triangle_count for m in sf.scene.meshes),
                                    f"{rel}: meshes")
        output = self._output(t, sf.inputs + referenced_inputs(data, self.folder)
                              + (self.manifest.resolve(),))
        return Job(line=n, output=str(output), scene=data, base=str(self.folder),
                   mesh_files=digests, shading=shading, size=size, srgb=srgb, bits=bits,
                   hash=job_hash(data, digests, shading, size, srgb, bits, output.suffix))

    def _scene(self, value) -> tuple[dict, Path, str]:
        """(scene data, path mesh files resolve from, label for its errors)."""
        if isinstance(value, dict):
            return value, self.manifest, "scene."
        if not isinstance(value, str) or not value:
            raise fail("scene", f"expected a scene file path or a table, got {value!r}")
        path = self.folder / value
        if path not in self._scenes:
            self._scenes[path] = parse_text(read_text(path), path)
        return self._scenes[path], path, f"{value}: "

    def _output(self, t: Table, inputs: tuple) -> Path:
        value = t.raw("output")
        if not isinstance(value, str) or not value:
            raise fail("output", f"expected a file path (string), got {value!r}")
        path = Path(os.path.abspath(self.folder / value))
        if path.suffix.lower() not in OUTPUT_SUFFIXES:
            raise fail("output", f"{value}: unsupported extension {path.suffix or '(none)'!r};"
                                 " use .png or .npy")
        exists = path.exists()
        if exists and path.is_dir():
            raise fail("output", f"{value}: is a folder")
        resolved = Path(os.path.realpath(path)) if exists or path.is_symlink() else path
        for source in inputs:  # already resolved by build_scene
            if resolved == source or (exists and os.path.samefile(path, source)):
                raise fail("output", f"{value}: is an input of this job (the manifest, a scene,"
                                     " a mesh file or a file one of them reads); choose "
                                     "another name")
        return path


def _parse_line(line: str) -> dict:
    try:
        data = json.loads(line, object_pairs_hook=no_duplicate_keys)
    except json.JSONDecodeError as exc:
        raise SceneError(f"1:{exc.colno}: JSON syntax error: {exc.msg}") from None
    except DuplicateKeyError as exc:
        raise SceneError(f"1:{duplicate_key_at(line)[1]}: JSON: duplicate key "
                         f"{exc.args[0]!r} in the object that starts here; keep one") from None
    if not isinstance(data, dict):
        raise SceneError("expected a JSON object per line (scene, output and overrides), got "
                         f"{type(data).__name__}")
    return data


def _line_size(t: Table):
    value = t.raw("size")
    if value is None:
        return None
    if isinstance(value, int) and not isinstance(value, bool):
        value = [value, value]      # one number N: N x N, as --size N
    if not isinstance(value, list) or len(value) != 2 or \
            not all(isinstance(x, int) and not isinstance(x, bool) for x in value):
        raise fail("size", f"expected [width, height] in pixels or one number N for N x N, "
                           f"got {value!r}")
    try:
        return check_size(value)
    except SceneError as exc:
        raise fail("size", str(exc).removeprefix("size: ")) from None


def merge_overrides(scene: dict, t: Table, line_folder: Path | None = None,
                    scene_folder: Path | None = None) -> dict:
    """``scene`` data with the line's overrides applied: ``camera`` keys merged, ``lights`` /
    ``ambient`` / ``background`` replaced, ``material`` set on every mesh.  Only what changes
    is copied; the rest is shared with ``scene`` (so a million jobs of one scene file hold
    one copy of it), and nothing is ever modified in place.  The files a line's material
    names (``brdf``, maps) are relative to ``line_folder`` (the manifest's, like every path
    of a line): they are rewritten relative to ``scene_folder``, which the scene's paths
    resolve against."""
    merged = dict(scene)
    if t.has("camera"):
        camera = t.raw("camera")
        if not isinstance(camera, dict):
            raise fail("camera", f"expected a table of camera keys, got {camera!r}")
        base = merged.get("camera", {})
        merged["camera"] = {**(base if isinstance(base, dict) else {}), **camera}
    for key in ("lights", "ambient", "background"):
        if t.has(key):
            merged[key] = t.raw(key)
    meshes = merged.get("meshes")
    if t.has("material") and isinstance(meshes, list):
        material = t.raw("material")
        if line_folder is not None and scene_folder is not None:
            material = _rebased(material, Path(line_folder), Path(scene_folder))
        merged["meshes"] = [dict(m, material=material) if isinstance(m, dict) else m
                            for m in meshes]
    return merged


def _rebased(material, line_folder: Path, scene_folder: Path):
    """A line's ``material`` with the relative paths of its brdf and maps (relative to the
    manifest's folder) made relative to ``scene_folder``; anything else as it is."""
    if not isinstance(material, dict) or line_folder.resolve() == scene_folder.resolve():
        return material

    def rebase(name):
        if not isinstance(name, str) or not name or Path(name).is_absolute():
            return name
        return os.path.relpath(line_folder / name, scene_folder)

    out = dict(material)
    for key in ("brdf", *MAP_FIELDS):
        value = out.get(key)
        if isinstance(value, dict) and "file" in value:
            out[key] = dict(value, file=rebase(value["file"]))
        elif key in out:
            out[key] = rebase(value)
    return out


def _blame(message: str, t: Table, label: str) -> str:
    """Name where a scene error came from: this line's override (``camera.fov_y: ...``) or
    the scene (``scene.toml: meshes[0].primitive: ...``, inline ``scene.meshes[0]...``)."""
    head = re.split(r"[.\[:]", message, maxsplit=1)[0]
    overridden = head in OVERRIDES and t.has(head)
    if head == "meshes" and t.has("material") and ".material" in message.split(":")[0]:
        return re.sub(r"^meshes\[\d+\]\.material", "material", message)  # set on all
    return message if overridden else label + message

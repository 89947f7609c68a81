"""Mesh files: any format trimesh reads, parsed from the file's own bytes only."""
from __future__ import annotations

import io
from pathlib import Path
from typing import Any

from glshade.io.meshcheck import check_stl, obj_face_problem
from glshade.model.errors import SceneError, warn_at_caller
from glshade.model.material import Material
from glshade.model.mesh import Mesh, MeshWarning


def load_mesh(path, material: Material | None = None, **kwargs) -> Mesh:
    """Load any format trimesh reads (OBJ, PLY, STL, OFF, GLB, ...) into a :class:`Mesh`.

    Only the named file is read: materials, textures or other files it refers to are not.
    Vertices repeated per triangle (STL) are merged, so normals smooth.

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
    path = Path(path)
    if not path.is_file():
        raise SceneError(f"{path}: no such mesh file{similar_files(path)}")
    try:
        tm = read_trimesh(path)
    except SceneError as exc:   # its message may start with the file's name: say it once
        raise SceneError(f"{path}: {str(exc).removeprefix(path.name + ': ')}") from None
    kwargs.setdefault("name", path.stem)
    try:
        return Mesh.from_trimesh(tm, material=material, **kwargs)
    except SceneError as exc:  # NaN coordinates, faces past the vertices: say which file
        raise SceneError(f"{path}: {exc}") from None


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
    """The ``trimesh.Trimesh`` in the file at ``path``, parsed from its bytes with a resolver
    that refuses every file it refers to (an OBJ's mtllib, textures); warns if it asked."""
    import trimesh

    resolver = _RefuseAll()
    data, ext = path.read_bytes(), path.suffix.lower()[1:]
    problem = check_stl(data, path.name) if ext == "stl" else None
    if problem:
        raise SceneError(problem)
    try:
        # no force="mesh": trimesh 4.5+ routes that through a Scene and drops file normals
        tm: Any = trimesh.load(io.BytesIO(data), file_type=ext, process=False,
                               resolver=resolver)  # type: ignore[arg-type]  # duck-typed resolver
        if isinstance(tm, trimesh.Scene):
            tm = tm.to_mesh() if tm.geometry else None
    except Exception as exc:  # trimesh raises many types; name the file and the cause
        raise SceneError(_read_error(exc, data, path.name, ext)) from None
    if not isinstance(tm, trimesh.Trimesh) or len(tm.faces) == 0:
        raise SceneError(f"{path.name} contains no triangles")
    if resolver.asked:
        warn_at_caller(f"{path.name}: refers to {', '.join(resolver.asked)}; not read (glshade "
                       "reads only the mesh file it is given)", MeshWarning)
    return tm


def _read_error(exc: Exception, data: bytes, name: str, ext: str) -> str:
    """Why trimesh failed on file ``name``, in the file's terms where that can be found."""
    problem = obj_face_problem(data, name) if ext == "obj" else None
    if problem:
        return problem
    if isinstance(exc, ImportError):   # trimesh's optional encoding detector: never the cause
        return (f"{name} is not readable as .{ext} text (not UTF-8); check that the file "
                f"is complete and really is a .{ext}")
    return f"trimesh could not read {name} ({type(exc).__name__}: {exc})"


class _RefuseAll:
    """A trimesh resolver that reads nothing and remembers what was asked for."""

    def __init__(self):
        self.asked = []

    def get(self, name):
        self.asked.append(str(name))
        raise OSError(f"glshade does not read files a mesh refers to ({name})")

    __getitem__ = get

    def namespaced(self, namespace):
        return self

    def keys(self):
        return []

    def write(self, name, data):
        raise OSError("read-only")

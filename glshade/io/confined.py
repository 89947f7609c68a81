"""The files a mesh file refers to (a glTF's external buffers, an OBJ's MTL), read only from
the mesh file's own folder.

A reference is refused, with a reason, when it is a URL, an absolute path, climbs out with
``..``, resolves (through a symlink) outside the folder, is no regular file, or is larger than
:data:`MAX_REFERENCED_BYTES`.  glTF URIs
are percent-decoded first (``my%20buffer.bin``).  Texture images are read by glshade itself
(:mod:`glshade.io.filetextures`: PNG / JPEG within a pixel budget), never through trimesh.
"""
from __future__ import annotations

import contextlib
import re
from collections.abc import Iterator
from contextvars import ContextVar
from pathlib import Path
from urllib.parse import unquote

#: bytes one referenced file may have (a glTF buffer, an MTL file)
MAX_REFERENCED_BYTES = 1 << 30
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".gif", ".bmp", ".tga", ".tif", ".tiff", ".webp",
                  ".ktx", ".ktx2", ".dds", ".exr", ".hdr")


_RECORDERS: ContextVar[tuple[list[Path], ...]] = ContextVar("glshade_confined_reads",
                                                           default=())


@contextlib.contextmanager
def recording_reads() -> Iterator[list[Path]]:
    """Collect, in a list, the resolved path of every file a mesh loader reads besides the
    mesh file itself (an MTL, a glTF buffer, a texture) while the block runs (this thread
    or task only; blocks nest).  The batch mesh cache fingerprints them (glshade.batch.
    meshcache): a loader that opens a referenced file must report it with
    :func:`note_read`."""
    opened: list[Path] = []
    token = _RECORDERS.set(_RECORDERS.get() + (opened,))
    try:
        yield opened
    finally:
        _RECORDERS.reset(token)


def note_read(path: Path) -> None:
    """Record that a loader read the referenced file ``path`` (see :func:`recording_reads`)."""
    for opened in _RECORDERS.get():
        opened.append(Path(path))


def reference_problem(folder: Path, name: str) -> str:
    """Why the file ``name`` a mesh in ``folder`` refers to may not be read, or ""."""
    text = unquote(str(name))
    if re.match(r"^[A-Za-z][A-Za-z0-9+.-]*://", text):
        return "a URL (only files in the mesh file's folder are read)"
    if text.startswith(("/", "\\")) or re.match(r"^[A-Za-z]:", text):
        return "an absolute path (only files in the mesh file's folder are read)"
    if ".." in re.split(r"[\\/]", text):
        return "it climbs out of the mesh file's folder ('..')"
    root = folder.resolve()
    target = (folder / text).resolve()
    if not target.is_relative_to(root):
        return f"a link to {target}, outside the mesh file's folder"
    if not target.is_file():
        where = "the mesh file's folder" if Path(text).parent == Path(".") else \
            f"{Path(text).parent.as_posix()}/ below the mesh file's folder"
        return f"no such file in {where}"
    if target.stat().st_size > MAX_REFERENCED_BYTES:
        return f"larger than {MAX_REFERENCED_BYTES >> 20} MiB"
    return ""


class FolderResolver:
    """A trimesh resolver that reads referenced files from one folder only, and remembers
    what it read (``read``), what it refused and why (``refused``: one line each, naming the
    mesh file and the reference) and which images it left unread (``images``)."""

    def __init__(self, folder: Path, mesh_name: str):
        self.folder, self.mesh_name = Path(folder), mesh_name
        self.read: list[Path] = []
        self.refused: list[str] = []
        self.images: list[str] = []
        self.blobs: dict[str, bytes] = {}

    def get(self, name) -> bytes:
        name = str(name)
        if Path(unquote(name)).suffix.lower() in IMAGE_SUFFIXES:
            self.images.append(name)
            raise OSError(f"glshade does not read textures ({name})")
        problem = reference_problem(self.folder, name)
        if problem:
            self.refused.append(f"{self.mesh_name}: refers to {name}; not read ({problem})")
            raise OSError(problem)
        path = (self.folder / unquote(name)).resolve()
        self.read.append(path)
        note_read(path)
        self.blobs[name] = path.read_bytes()
        return self.blobs[name]

    __getitem__ = get

    def read_file(self, name) -> bytes:
        """The bytes of ``name`` in the folder (a texture image), under the same confinement;
        SceneError naming the reference and the reason otherwise."""
        from glshade.model.errors import SceneError

        problem = reference_problem(self.folder, str(name))
        if problem:
            raise SceneError(f"{name}: not read ({problem})")
        path = (self.folder / unquote(str(name))).resolve()
        self.read.append(path)
        note_read(path)
        return path.read_bytes()

    def namespaced(self, namespace):
        return self

    def keys(self):
        return []

    def write(self, name, data):
        raise OSError("read-only")

"""What is wrong with a mesh file trimesh could not read, said in the file's own terms.

trimesh reports a bad OBJ face as a NumPy ``IndexError`` (0-based, no line) and a truncated
binary STL as whatever its text fallback met (``ModuleNotFoundError: charset_normalizer``).
:func:`check_stl` (cheap: the size against the header) runs before trimesh;
:func:`obj_face_problem` (a scan of the lines) runs only after trimesh failed, so a good
file costs nothing extra.
"""
from __future__ import annotations

import struct

STL_HEADER = 84      # bytes: an 80-byte header and a uint32 triangle count
STL_TRIANGLE = 50    # bytes: normal, three corners (12 float32) and a uint16 attribute


def is_ascii_stl(data: bytes) -> bool:
    """True for STL text (``solid`` ... ``facet`` ...), False for a binary STL."""
    return (data.lstrip()[:5].lower() == b"solid" and b"\0" not in data[:4096]
            and (b"facet" in data[:4096] or b"endsolid" in data))


def check_stl(data: bytes, name: str) -> str | None:
    """None if ``data`` is STL text or a binary STL of the size its header says, else why
    not (sizes in bytes), naming file ``name``."""
    if is_ascii_stl(data):
        return None
    if len(data) < STL_HEADER:
        return (f"{name}: too short for an STL ({len(data)} bytes; a binary STL has an "
                f"{STL_HEADER}-byte header and triangle count) and not STL text; the file is "
                "truncated or not an STL")
    count = struct.unpack_from("<I", data, 80)[0]
    expected = STL_HEADER + STL_TRIANGLE * count
    if len(data) == expected:
        return None
    state = "truncated" if len(data) < expected else "damaged (longer than its header says)"
    return (f"{name}: binary STL is {state}: its header says {count} triangles, which take "
            f"{STL_HEADER} + {STL_TRIANGLE}*{count} = {expected} bytes, but the file has "
            f"{len(data)} bytes; copy or export it again")


def obj_face_problem(data: bytes, name: str) -> str | None:
    """The first OBJ face (``f`` line) with a vertex index that names no vertex, as
    ``"NAME: face N (line L) refers to vertex K but the file has V vertices"``, or None."""
    lines = data.split(b"\n")
    total = sum(1 for ln in lines if ln[:2] in (b"v ", b"v\t"))
    seen = faces = 0
    for number, line in enumerate(lines, 1):
        head = line[:2]
        if head in (b"v ", b"v\t"):
            seen += 1
        elif head in (b"f ", b"f\t"):
            faces += 1
            for token in line.split()[1:]:
                bad = _bad_index(token.split(b"/")[0], seen, total)
                if bad:
                    return f"{name}: face {faces} (line {number}) {bad}"
    return None


def _bad_index(token: bytes, seen: int, total: int) -> str | None:
    """What is wrong with one face index (``seen``: vertices before this face, ``total``: in
    the file), or None if it names a vertex."""
    try:
        k = int(token)
    except ValueError:
        return None
    if k > total:
        return f"refers to vertex {k} but the file has {total} vertices"
    if k < 0 and seen + k < 0:
        return (f"refers to vertex {k} ({-k} back) but only {seen} vertices come before "
                "it")
    return None


def check_gltf(data: bytes, name: str) -> str | None:
    """Why the bytes of ``name`` cannot be a ``.gltf`` (JSON text starting with ``{``; a web
    page saved under the name is the usual case), or None."""
    head = data.lstrip(b"\xef\xbb\xbf \t\r\n")[:1]
    if head == b"{":
        return None
    start = data.lstrip()[:24].decode("utf-8", "replace")
    return (f"{name}: not glTF JSON (it starts with {start!r}); a .gltf is a JSON file "
            "starting with '{' (a binary glTF is a .glb)")


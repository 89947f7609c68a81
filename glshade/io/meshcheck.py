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

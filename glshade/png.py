"""PNG encoding of 8- and 16-bit RGB / RGBA levels, with the colour chunks the caller gives.

Every PNG glshade writes comes from :func:`encode_png`: rows filtered with PNG's *Sub* filter
in NumPy (the best of None / Sub / Up for rendered images at every level measured), then one
deflate call by the library that ``compression`` names:

* ``"fast"`` (the default): ISA-L (package ``isal``) at level 2; without it libdeflate
  (package ``deflate``) at level 1; without either the standard library's zlib at level 1.
* ``"small"``: libdeflate at level 9; without it zlib at level 9.
* a level 0-9: libdeflate at that level (0 stores), without it zlib.

The choice was made by measurement on glshade's own renders (``python -m glshade.bench.png``;
the table and the reasons are in docs/bench/png.md).  Whatever the library, the file decodes
to exactly the levels given: only the size and the time differ.  The deflate calls of all
three release the GIL, so a thread can encode while another renders.
"""
from __future__ import annotations

import struct
import zlib
from collections.abc import Callable, Sequence
from functools import cache

import numpy as np

from glshade.model.errors import GlshadeError

COMPRESSIONS = ("fast", "small")
DEFAULT_COMPRESSION = "fast"
SIGNATURE = b"\x89PNG\r\n\x1a\n"
SUB = 1  # PNG filter type: each byte minus the same byte of the pixel to its left


def check_compression(value, field: str = "compression") -> str | int:
    """``value`` if it is ``"fast"``, ``"small"`` or a level 0-9 (an int, or its digit as a
    string, as a command line gives it); GlshadeError naming ``field`` otherwise."""
    if isinstance(value, str) and value.isdigit():
        value = int(value)
    if value in COMPRESSIONS or (type(value) is int and 0 <= value <= 9):
        return value
    raise GlshadeError(f"{field}: expected 'fast', 'small' or a level 0-9, got {value!r}")


Deflate = Callable[[bytes | memoryview], bytes]


def deflater(compression: str | int = DEFAULT_COMPRESSION) -> tuple[str, Deflate]:
    """(``"library level"``, a function bytes -> zlib stream) for ``compression``."""
    return _deflater(check_compression(compression))


@cache
def _deflater(compression: str | int) -> tuple[str, Deflate]:
    isal, libdeflate = _isal(), _libdeflate()
    if compression == "fast" and isal is not None:
        return "isal 2", lambda data: isal.compress(data, 2)
    level = compression if isinstance(compression, int) else {"fast": 1, "small": 9}[compression]
    if libdeflate is not None:
        return f"libdeflate {level}", lambda data: bytes(libdeflate.zlib_compress(data, level))
    return f"zlib {level}", lambda data: zlib.compress(data, level)


def _isal():
    try:
        from isal import isal_zlib
    except ImportError:
        return None
    return isal_zlib


def _libdeflate():
    try:
        import deflate
    except ImportError:
        return None
    return deflate


def sub_filtered(pixels: np.ndarray) -> np.ndarray:
    """(H, 1 + W * C * B) uint8: each row of ``pixels`` ((H, W, C) uint8, or uint16 stored
    big-endian, B bytes per sample) as PNG's Sub filter writes it, led by its filter byte."""
    h, w, c = pixels.shape
    rows = (pixels.astype(">u2") if pixels.dtype == np.uint16 else pixels).reshape(h, -1)
    rows = rows.view(np.uint8)
    bpp = c * pixels.dtype.itemsize
    out = np.empty((h, rows.shape[1] + 1), np.uint8)
    out[:, 0] = SUB
    out[:, 1:1 + bpp] = rows[:, :bpp]
    np.subtract(rows[:, bpp:], rows[:, :-bpp], out=out[:, 1 + bpp:])  # wraps mod 256
    return out


def chunk(tag: bytes, data: bytes) -> bytes:
    """One PNG chunk: length, tag, data, CRC-32 of tag and data."""
    return (struct.pack(">I", len(data)) + tag + data
            + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF))


#: tag of glshade's coverage chunk: ancillary, private, and unsafe to copy (the last letter's
#: case), so a tool that edits the pixels drops it instead of keeping a stale mask
COVERAGE_TAG = b"glCV"


def coverage_chunk(mask: np.ndarray) -> tuple[bytes, bytes]:
    """The (tag, data) of a plain RGB PNG's coverage: (H, W) bool ``mask``, as width and
    height (big-endian uint32) and the zlib-deflated rows of its bits (``numpy.packbits``, each
    row padded to whole bytes).  Viewers ignore the chunk; :func:`glshade.diff` and ``glshade
    diff`` read it as the image's coverage, as they read an alpha channel."""
    m = np.ascontiguousarray(mask, bool)
    h, w = m.shape
    bits = np.packbits(m, axis=1).tobytes()
    return COVERAGE_TAG, struct.pack(">II", w, h) + zlib.compress(bits, 1)


def encode_png(pixels: np.ndarray, chunks: Sequence[tuple[bytes, bytes]] = (),
               compression: str | int = DEFAULT_COMPRESSION) -> bytes:
    """The PNG file of ``pixels``: (H, W, 3) or (H, W, 4) uint8 or uint16 levels, row 0 at
    the top.  chunks: (tag, data) pairs written between IHDR and the image data (the colour
    chunks of :func:`glshade.frame.colour_chunks`).  compression: see the module docs."""
    pixels = np.asarray(pixels)
    if pixels.ndim != 3 or pixels.shape[2] not in (3, 4) or \
            pixels.dtype not in (np.uint8, np.uint16):
        raise GlshadeError(f"pixels: expected (H, W, 3 or 4) uint8 or uint16 levels, got "
                           f"{pixels.shape} {pixels.dtype}")
    h, w, c = pixels.shape
    _, deflate = deflater(compression)
    header = struct.pack(">IIBBBBB", w, h, 8 * pixels.dtype.itemsize, 2 if c == 3 else 6,
                         0, 0, 0)
    return b"".join([SIGNATURE, chunk(b"IHDR", header),
                     *(chunk(tag, data) for tag, data in chunks),
                     chunk(b"IDAT", deflate(sub_filtered(pixels).data)), chunk(b"IEND", b"")])

"""Image files as arrays: the baselines and frames that :func:`glshade.diff` compares.

``.png``: 8-bit (through Pillow) or 16-bit RGB / RGBA (decoded here: Pillow drops 16-bit colour
to 8 bits by truncation, which would move levels); ``.npy``: a plain array (never unpickled).
An alpha channel, where there is one, is the image's coverage (see :func:`glshade.diff`).
"""
from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np

from glshade.model.errors import GlshadeError
from glshade.png import COVERAGE_TAG

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


class ImageFileError(GlshadeError, ValueError):
    """An image file that cannot be read; the message starts with the file name."""


def read_image(path) -> np.ndarray:
    """(H, W, 3) or (H, W, 4) array of ``path``: uint8 (8-bit PNG), uint16 (16-bit PNG), or
    whatever dtype a ``.npy`` holds (float: linear colour).  Alpha, if any, is the last
    channel.  Raises :class:`ImageFileError` naming the file."""
    arr = read_array(Path(path))
    if arr.ndim != 3 or arr.shape[2] not in (3, 4):
        raise ImageFileError(f"{path}: expected an (H, W, 3) or (H, W, 4) image, got shape "
                             f"{arr.shape}")
    if arr.dtype not in (np.uint8, np.uint16) and arr.dtype.kind != "f":
        raise ImageFileError(f"{path}: expected float, uint8 or uint16 values, got {arr.dtype}")
    return arr


def read_array(path: Path, grey: bool = False) -> np.ndarray:
    """The raw array of a ``.png`` or ``.npy`` file (``grey``: 8-bit PNGs as one channel)."""
    if not path.is_file():
        raise ImageFileError(f"{path}: no such file")
    suffix = path.suffix.lower()
    if suffix == ".npy":
        try:
            return np.load(path, allow_pickle=False)  # never unpickle: no code from files
        except ValueError as exc:
            raise ImageFileError(f"{path}: not a plain .npy array ({exc})") from None
    if suffix != ".png":
        raise ImageFileError(f"{path}: unsupported extension {suffix or '(none)'!r}; "
                             "use .png or .npy")
    return decode_png(path.read_bytes(), path, grey)


def decode_png(data: bytes, path="PNG data", grey: bool = False) -> np.ndarray:
    """The array of PNG bytes, as :func:`read_array` gives it (``path`` names the source in
    errors)."""
    if data[:8] != PNG_SIGNATURE:
        raise ImageFileError(f"{path}: not a PNG file")
    if len(data) > 24 and data[24] == 16:
        return _read_png16(data, path)
    import io

    from PIL import Image

    try:
        with Image.open(io.BytesIO(data)) as im:
            mode = "L" if grey else ("RGBA" if "A" in im.getbands() or "transparency" in im.info
                                     else "RGB")
            return np.asarray(im.convert(mode))
    except OSError as exc:  # Pillow's UnidentifiedImageError too: a damaged or truncated file
        raise ImageFileError(f"{path}: not a readable PNG ({exc})") from None


def png_encoding(path) -> str | None:
    """"sRGB" or "linear", as a PNG file's colour chunks say (an ``sRGB`` chunk or ``gAMA``
    1/2.2: sRGB; ``gAMA`` 1.0: linear); None for an untagged PNG or any other file."""
    path = Path(path)
    if path.suffix.lower() != ".png" or not path.is_file():
        return None
    data = path.read_bytes()
    if data[:8] != PNG_SIGNATURE:
        return None
    gamma = None
    try:
        for tag, body in _chunks(data, path):
            if tag in (b"IDAT", b"IEND"):
                break
            if tag == b"sRGB":
                return "sRGB"
            if tag == b"gAMA" and len(body) == 4:
                gamma = struct.unpack(">I", body)[0]
    except ImageFileError:   # damaged: read_image names the problem
        return None
    return None if gamma is None else {100000: "linear", 45455: "sRGB"}.get(gamma)


def png_coverage(path) -> np.ndarray | None:
    """(H, W) bool coverage of a PNG that glshade wrote as plain RGB (its ``glCV`` chunk,
    :func:`glshade.png.coverage_chunk`); None when it has none or is not a PNG.  Raises
    :class:`ImageFileError` naming the file when the chunk is damaged or of another size."""
    path = Path(path)
    if path.suffix.lower() != ".png" or not path.is_file():
        return None
    data = path.read_bytes()
    if data[:8] != PNG_SIGNATURE or len(data) < 24:
        return None
    width, height = struct.unpack(">II", data[16:24])
    try:
        found = next((body for tag, body in _chunks(data, path) if tag == COVERAGE_TAG), None)
    except ImageFileError:   # damaged: read_image names the problem
        return None
    if found is None:
        return None
    try:
        w, h = struct.unpack(">II", found[:8])
        bits = np.frombuffer(zlib.decompress(found[8:]), np.uint8)
        if (w, h) != (width, height) or bits.size != h * ((w + 7) // 8):
            raise ValueError(f"a {w}x{h} mask in a {width}x{height} image")
    except (struct.error, zlib.error, ValueError) as exc:
        raise ImageFileError(f"{path}: damaged glshade coverage chunk (glCV: {exc}); "
                             "re-render it, or pass --mask") from None
    return np.unpackbits(bits.reshape(h, -1), axis=1, count=w).astype(bool)


def _chunks(data: bytes, path):
    pos = 8
    while pos + 8 <= len(data):
        length, tag = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if len(body) != length:
            raise ImageFileError(f"{path}: truncated PNG ({tag.decode('latin-1')} chunk)")
        yield tag, body
        pos += 12 + length


def _read_png16(data: bytes, path) -> np.ndarray:
    """(H, W, 3 | 4) uint16 of a 16-bit RGB or RGBA, non-interlaced PNG."""
    chunks = list(_chunks(data, path))
    if not chunks or chunks[0][0] != b"IHDR":
        raise ImageFileError(f"{path}: PNG without an IHDR chunk")
    w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", chunks[0][1])
    if ctype not in (2, 6) or interlace != 0:
        raise ImageFileError(f"{path}: 16-bit PNG of colour type {ctype}"
                             f"{', interlaced' if interlace else ''}; glshade reads 16-bit "
                             "RGB or RGBA, not interlaced (or save the image as .npy)")
    channels = 3 if ctype == 2 else 4
    try:
        raw = zlib.decompress(b"".join(body for tag, body in chunks if tag == b"IDAT"))
    except zlib.error as exc:
        raise ImageFileError(f"{path}: corrupt PNG image data ({exc})") from None
    stride = w * channels * 2
    if len(raw) != h * (stride + 1):
        raise ImageFileError(f"{path}: PNG image data has {len(raw)} bytes, expected "
                             f"{h * (stride + 1)}")
    rows = np.frombuffer(raw, np.uint8).reshape(h, stride + 1)
    out = np.zeros((h, stride), np.uint8)
    prior = np.zeros(stride, np.uint8)
    for r in range(h):
        out[r] = unfilter(int(rows[r, 0]), rows[r, 1:], prior, channels * 2, path)
        prior = out[r]
    return out.view(">u2").reshape(h, w, channels).astype(np.uint16)


def unfilter(kind: int, line: np.ndarray, prior: np.ndarray, bpp: int, path) -> np.ndarray:
    """One PNG scanline (uint8 bytes) undone from filter ``kind`` (0..4) given the row above
    (``prior``) and ``bpp`` bytes per pixel (PNG specification, section 9)."""
    if kind == 0:
        return line
    if kind == 1:   # Sub: a running sum per byte lane, modulo 256
        return (np.cumsum(line.reshape(-1, bpp), axis=0, dtype=np.int64) % 256) \
            .astype(np.uint8).ravel()
    if kind == 2:   # Up
        return line + prior
    if kind not in (3, 4):
        raise ImageFileError(f"{path}: unknown PNG filter type {kind}")
    out = np.zeros(len(line), np.int64)
    x, b = line.astype(np.int64), prior.astype(np.int64)
    for i in range(len(line)):  # Average and Paeth depend on the byte just decoded
        a = out[i - bpp] if i >= bpp else 0
        if kind == 3:
            out[i] = (x[i] + (a + b[i]) // 2) % 256
            continue
        c = b[i - bpp] if i >= bpp else 0
        p = a + b[i] - c
        pa, pb, pc = abs(p - a), abs(p - b[i]), abs(p - c)
        pred = a if pa <= pb and pa <= pc else (b[i] if pb <= pc else c)
        out[i] = (x[i] + pred) % 256
    return out.astype(np.uint8)

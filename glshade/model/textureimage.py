"""Texels of PNG / JPEG bytes or files (for :meth:`glshade.Texture.from_file`, and the maps
mesh files name: :mod:`glshade.io.filetextures`), decoded within a pixel budget checked
on the image header *before* any pixel is decoded (a decompression bomb is refused in one
line naming the file).

8-bit images give uint8 texels; 16-bit grey PNGs (Pillow mode ``I;16``) are kept at 16 bits
(uint16; ``Texture`` stores them as float32 linear values); grey, grey + alpha and palette
images are expanded to RGB(A).  Pillow reads 16-bit RGB(A) PNGs at 8 bits per channel.
"""
from __future__ import annotations

import io
import warnings
from pathlib import Path, PurePath
from typing import Any

import numpy as np

from glshade.model.errors import SceneError

MAX_TEXTURE_SIDE = 8192   # llvmpipe's GL_MAX_TEXTURE_SIZE is 16384; 8192 keeps uploads sane

#: texels one texture image may have (checked on its header before decoding)
MAX_TEXTURE_PIXELS = 16 * 1024 * 1024
_MAGIC = {b"\x89PNG\r\n\x1a\n": "PNG", b"\xff\xd8\xff": "JPEG"}


def image_kind(data: bytes) -> str | None:
    """"PNG" or "JPEG" from the file's first bytes, else None."""
    for magic, kind in _MAGIC.items():
        if data.startswith(magic):
            return kind
    return None


def header_size(data: bytes, kind: str) -> tuple[int, int] | None:
    """(width, height) from a PNG's IHDR or a JPEG's start-of-frame marker, read from the
    bytes without decoding anything; None where the header is missing."""
    import struct

    if kind == "PNG":
        if len(data) < 24 or data[12:16] != b"IHDR":
            return None
        width, height = struct.unpack(">II", data[16:24])
        return int(width), int(height)
    i = 2
    while i + 9 < len(data):
        if data[i] != 0xFF:
            return None
        marker = data[i + 1]
        if marker in (0xD8, 0x01) or 0xD0 <= marker <= 0xD7:
            i += 2
            continue
        length = struct.unpack(">H", data[i + 2:i + 4])[0]
        if 0xC0 <= marker <= 0xCF and marker not in (0xC4, 0xC8, 0xCC):
            height, width = struct.unpack(">HH", data[i + 5:i + 9])
            return int(width), int(height)
        i += 2 + length
    return None


def decode_texels(data: bytes, name: str, max_pixels: int = MAX_TEXTURE_PIXELS
                  ) -> np.ndarray:
    """(H, W, 3|4) texels (uint8, or uint16 for a 16-bit grey PNG; row 0 = top) of PNG / JPEG
    bytes ``data`` (file ``name``); SceneError, one line naming ``name``, for another format,
    a corrupt file, or more than ``max_pixels`` texels (read from the header, before
    decoding) or a side over :data:`MAX_TEXTURE_SIDE`."""
    from PIL import Image

    kind = image_kind(data)
    if kind is None:
        raise SceneError(f"{name}: not a PNG or JPEG image (glshade reads only those)")
    size = header_size(data, kind)
    if size is None:
        raise SceneError(f"{name}: a {kind} whose header gives no image size (truncated?)")
    width, height = size
    if width * height > max_pixels or max(width, height) > MAX_TEXTURE_SIDE:
        raise SceneError(f"{name}: {width}x{height} texels is over the texture budget "
                         f"({max_pixels:,} texels, {MAX_TEXTURE_SIDE} per side); not decoded "
                         "-- downscale the image")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", Image.DecompressionBombWarning)
            image: Any = Image.open(io.BytesIO(data))
            if image.size != (width, height):
                raise SceneError(f"{name}: its header sizes disagree ({width}x{height} and "
                                 f"{image.size[0]}x{image.size[1]})")
            texels = _texels(image)
    except SceneError:
        raise
    except Exception as exc:   # PIL raises many types for corrupt files
        raise SceneError(f"{name}: a {kind} that cannot be decoded ({type(exc).__name__}: "
                         f"{exc})") from None
    return texels


def _texels(image: Any) -> np.ndarray:
    """(H, W, 3|4) uint8 texels of a decoded PIL image, or (H, W, 3) uint16 for a 16-bit
    grey one (``I;16`` modes; ``I`` holds 16-bit values for a PNG)."""
    if image.mode.startswith("I;16") or image.mode == "I":
        grey = np.asarray(image).astype(np.int64)
        if grey.min() < 0 or grey.max() > 65535:
            raise ValueError(f"{image.mode} texels outside 0..65535")
        return np.repeat(grey.astype(np.uint16)[..., None], 3, axis=2)
    alpha = "A" in image.getbands() or "transparency" in image.info
    return np.asarray(image.convert("RGBA" if alpha else "RGB"), dtype=np.uint8)


def read_texels(path: str | PurePath, max_pixels: int = MAX_TEXTURE_PIXELS) -> np.ndarray:
    """:func:`decode_texels` of the file at ``path``; SceneError naming the path for a
    missing, unreadable or refused file."""
    path = Path(path)
    if not path.is_file():
        raise SceneError(f"{path}: no such image file")
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise SceneError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    try:
        return decode_texels(data, path.name, max_pixels)
    except SceneError as exc:   # name the whole path, once
        raise SceneError(f"{path}: {str(exc).removeprefix(path.name + ': ')}") from None

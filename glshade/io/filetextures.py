"""Texture images that mesh files refer to (an MTL's ``map_Kd``, a glTF's
``baseColorTexture``), read as :class:`glshade.Texture`: only PNG and JPEG, only from the
mesh file's folder (:mod:`glshade.io.confined`) or the file's own buffers, and only within a
pixel budget checked on the image header *before* any pixel is decoded (a decompression bomb
is refused in one line naming the file).

Colour maps (diffuse, specular, emissive) are sRGB; normal maps linear.  Filters: "bilinear"
unless a glTF sampler asks for nearest or for mipmaps ("trilinear").
"""
from __future__ import annotations

import io
import warnings
from typing import Any, cast

import numpy as np

from glshade.model.errors import SceneError
from glshade.model.texture import MAX_TEXTURE_SIDE, ColorSpace, Filter, Texture, Wrap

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


def decode_texture(data: bytes, name: str, colorspace: str = "srgb", *, wrap: str = "repeat",
                   filter: str = "bilinear", max_pixels: int = MAX_TEXTURE_PIXELS) -> Texture:
    """The :class:`Texture` of PNG / JPEG bytes ``data`` (file ``name``); SceneError, one line
    naming ``name``, for another format, a corrupt file, or more than ``max_pixels`` texels
    (read from the header, before decoding) or a side over the texture limit."""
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
            image = image.convert("RGBA" if "A" in image.getbands() else "RGB")
            texels = np.asarray(image, dtype=np.uint8)
    except SceneError:
        raise
    except Exception as exc:   # PIL raises many types for corrupt files
        raise SceneError(f"{name}: a {kind} that cannot be decoded ({type(exc).__name__}: "
                         f"{exc})") from None
    return Texture(texels, colorspace=cast(ColorSpace, colorspace), wrap=cast(Wrap, wrap),
                   filter=cast(Filter, filter), name=name)


#: glTF sampler enums -> glshade's wrap modes and filters
_GLTF_WRAP = {10497: "repeat", 33071: "clamp", 33648: "mirror"}
_GLTF_MIPMAPPED = {9984, 9985, 9986, 9987}
_GLTF_MAPS = (("baseColorTexture", "diffuse_map", "srgb"),
              ("emissiveTexture", "emissive_map", "srgb"),
              ("normalTexture", "normal_map", "linear"))


def gltf_texture_refs(doc: dict) -> dict[str, dict[str, tuple[int, str, str, str]]]:
    """{material name: {Material map field: (image index, colorspace, wrap, filter)}} of a
    glTF document's named materials (base colour, emissive and normal textures on
    TEXCOORD_0; the sampler's wrapS and filters)."""
    def items(key):
        value = doc.get(key, [])
        return value if isinstance(value, list) else []

    textures, samplers, out = items("textures"), items("samplers"), {}
    for m in items("materials"):
        if not isinstance(m, dict) or not isinstance(m.get("name"), str):
            continue
        maps = {}
        pbr = m.get("pbrMetallicRoughness") or {}
        for key, field, colorspace in _GLTF_MAPS:
            ref = (pbr if key == "baseColorTexture" else m).get(key)
            if not isinstance(ref, dict) or ref.get("texCoord", 0) != 0:
                continue
            t = ref.get("index")
            tex = textures[t] if isinstance(t, int) and 0 <= t < len(textures) else None
            if not isinstance(tex, dict) or not isinstance(tex.get("source"), int):
                continue
            s = tex.get("sampler")
            sampler = samplers[s] if isinstance(s, int) and 0 <= s < len(samplers) and \
                isinstance(samplers[s], dict) else {}
            wrap = _GLTF_WRAP.get(sampler.get("wrapS", 10497), "repeat")
            filt = "nearest" if sampler.get("magFilter") == 9728 else \
                "trilinear" if sampler.get("minFilter") in _GLTF_MIPMAPPED else "bilinear"
            maps[field] = (tex["source"], colorspace, wrap, filt)
        if maps:
            out[m["name"]] = maps
    return out


def gltf_image_bytes(doc: dict, index: int, binary: bytes | None, read) -> tuple[bytes, str]:
    """(bytes, name for messages) of glTF image ``index``: a data URI, a file read with
    ``read(uri)`` (the confined resolver), or a buffer view of ``binary`` (a GLB's BIN chunk)
    or of a buffer file; SceneError naming the image otherwise."""
    import base64

    def items(key: str) -> list:
        value = doc.get(key)
        return value if isinstance(value, list) else []

    images, views, buffers = items("images"), items("bufferViews"), items("buffers")
    image = images[index] if 0 <= index < len(images) else None
    if not isinstance(image, dict):
        raise SceneError(f"image {index}: no such image in the file")
    uri = image.get("uri")
    if isinstance(uri, str):
        if uri.startswith("data:"):
            return base64.b64decode(uri.split(",", 1)[-1]), f"image {index} (data URI)"
        return read(uri), uri
    view = views[image["bufferView"]] if isinstance(image.get("bufferView"), int) and \
        0 <= image["bufferView"] < len(views) else None
    if not isinstance(view, dict) or not isinstance(view.get("buffer"), int) or \
            not 0 <= view["buffer"] < len(buffers):
        raise SceneError(f"image {index}: refers to no buffer view")
    buffer = buffers[view["buffer"]]
    if isinstance(buffer, dict) and isinstance(buffer.get("uri"), str):
        data = gltf_image_bytes({"images": [{"uri": buffer["uri"]}]}, 0, None, read)[0]
    elif binary is not None:
        data = binary
    else:
        raise SceneError(f"image {index}: its buffer has no data")
    start = int(view.get("byteOffset", 0))
    return data[start:start + int(view.get("byteLength", 0))], \
        str(image.get("name") or f"image {index}")


def glb_binary(data: bytes) -> bytes | None:
    """The BIN chunk of a GLB file's bytes, or None."""
    import struct

    if len(data) < 20 or data[:4] != b"glTF":
        return None
    offset = 12
    while offset + 8 <= len(data):
        length, kind = struct.unpack_from("<II", data, offset)
        if kind == 0x004E4942:
            return data[offset + 8:offset + 8 + length]
        offset += 8 + length
    return None

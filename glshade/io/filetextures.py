"""Texture images that mesh files refer to (an MTL's ``map_Kd``, a glTF's
``baseColorTexture``), read as :class:`glshade.Texture`: only PNG and JPEG, only from the
mesh file's folder (:mod:`glshade.io.confined`) or the file's own buffers, and only within a
pixel budget checked on the image header *before* any pixel is decoded (a decompression bomb
is refused in one line naming the file).

Colour maps (diffuse, specular, emissive) are sRGB; normal maps linear.  Filters: "bilinear"
unless a glTF sampler asks for nearest or for mipmaps ("trilinear").
"""
from __future__ import annotations

from typing import cast

from glshade.model.errors import SceneError
from glshade.model.texture import ColorSpace, Filter, Texture, Wrap
from glshade.model.textureimage import MAX_TEXTURE_PIXELS as MAX_TEXTURE_PIXELS
from glshade.model.textureimage import decode_texels
from glshade.model.textureimage import header_size as header_size
from glshade.model.textureimage import image_kind as image_kind


def decode_texture(data: bytes, name: str, colorspace: str = "srgb", *, wrap: str = "repeat",
                   filter: str = "bilinear", max_pixels: int = MAX_TEXTURE_PIXELS) -> Texture:
    """The :class:`Texture` (named ``name``) of PNG / JPEG bytes ``data``:
    :func:`glshade.model.textureimage.decode_texels` (SceneError, one line naming ``name``,
    for another format, a corrupt file, or over the pixel budget, checked on the header
    before decoding).  Options as for :class:`Texture`."""
    return Texture(decode_texels(data, name, max_pixels), colorspace=cast(ColorSpace, colorspace),
                   wrap=cast(Wrap, wrap), filter=cast(Filter, filter), name=name)

#: the key of a glTF material's metallic-roughness texture among its maps: not a Material
#: field, it is baked into the diffuse and specular maps (glshade.io.gltfpbr)
METALLIC_ROUGHNESS = "metallic_roughness"
#: glTF sampler enums -> glshade's wrap modes and filters
_GLTF_WRAP = {10497: "repeat", 33071: "clamp", 33648: "mirror"}
_GLTF_MIPMAPPED = {9984, 9985, 9986, 9987}
_GLTF_MAPS = (("baseColorTexture", "diffuse_map", "srgb"),
              ("metallicRoughnessTexture", METALLIC_ROUGHNESS, "linear"),
              ("emissiveTexture", "emissive_map", "srgb"),
              ("normalTexture", "normal_map", "linear"))
_PBR_KEYS = ("baseColorTexture", "metallicRoughnessTexture")   # in pbrMetallicRoughness


def gltf_texture_refs(doc: dict) -> tuple[dict[str, dict[str, tuple[int, str, str, str]]],
                                          list[str]]:
    """({material key: {Material map field: (image index, colorspace, wrap, filter)}}, notes)
    of a glTF document's materials, keyed as :func:`glshade.io.filematerials.
    gltf_material_keys` (by index, named or not): base colour, emissive and normal textures
    on TEXCOORD_0, with the sampler's wrapS and filters, and the metallic-roughness texture
    as :data:`METALLIC_ROUGHNESS` (baked with the base colour by glshade.io.gltfpbr).  The
    base colour texture of a material with metallicFactor > 0 (glTF's default is 1) is its
    ``specular_map`` too (a metal's ks is its base colour; exact for metallic 1, baked
    otherwise).  A map that cannot be drawn (another
    texture coordinate set, a texture index past the file's textures, a texture without an
    image source) is one note saying so, and is left out."""
    from glshade.io.filematerials import gltf_material_keys

    def items(key):
        value = doc.get(key, [])
        return value if isinstance(value, list) else []

    textures, samplers = items("textures"), items("samplers")
    out: dict[str, dict[str, tuple[int, str, str, str]]] = {}
    notes: list[str] = []
    for m, mkey in zip(items("materials"), gltf_material_keys(doc), strict=True):
        if not isinstance(m, dict):
            continue
        maps = {}
        pbr = m.get("pbrMetallicRoughness") or {}
        for key, field, colorspace in _GLTF_MAPS:
            ref = (pbr if key in _PBR_KEYS else m).get(key) \
                if isinstance(pbr, dict) else None
            if ref is None:
                continue
            where = f"material {mkey!r}: {field} ({key}) not drawn"
            if not isinstance(ref, dict):
                notes.append(f"{where} (expected an object with an index)")
                continue
            if ref.get("texCoord", 0) != 0:
                notes.append(f"{where} (it uses TEXCOORD_{ref.get('texCoord')}; glshade "
                             "reads TEXCOORD_0 only)")
                continue
            t = ref.get("index")
            tex = textures[t] if isinstance(t, int) and 0 <= t < len(textures) else None
            if not isinstance(tex, dict):
                notes.append(f"{where} (texture index {t!r}: the file has "
                             f"{len(textures)} texture{'s' * (len(textures) != 1)})")
                continue
            if not isinstance(tex.get("source"), int):
                notes.append(f"{where} (texture {t} names no image source; glshade reads "
                             "PNG / JPEG sources, not texture extensions)")
                continue
            s = tex.get("sampler")
            sampler = samplers[s] if isinstance(s, int) and 0 <= s < len(samplers) and \
                isinstance(samplers[s], dict) else {}
            wrap = _GLTF_WRAP.get(sampler.get("wrapS", 10497), "repeat")
            filt = "nearest" if sampler.get("magFilter") == 9728 else \
                "trilinear" if sampler.get("minFilter") in _GLTF_MIPMAPPED else "bilinear"
            maps[field] = (tex["source"], colorspace, wrap, filt)
            if field == "emissive_map" and not _nonzero(m.get("emissiveFactor")):
                notes.append(f"material {mkey!r}: an emissiveTexture but emissiveFactor "
                             f"{'is 0' if 'emissiveFactor' in m else 'absent'} (glTF's "
                             "default is 0), so the texture emits nothing; give "
                             "emissiveFactor [1, 1, 1] to see it")
            metal = pbr.get("metallicFactor", 1.0)
            if field == "diffuse_map" and isinstance(metal, (int, float)) and metal > 0:
                maps["specular_map"] = maps[field]   # a metal's ks is its base colour
                if "metallicFactor" not in pbr:
                    notes.append(f"material {mkey!r}: no metallicFactor, so glTF's default "
                                 "1 (a metal) applies: the base colour texture tints only "
                                 "highlights (specular_map); give metallicFactor 0 for a "
                                 "painted, non-metal surface (trimesh's exports leave it out)")
        if maps:
            out[mkey] = maps
    return out, notes


def _nonzero(factor) -> bool:
    """True if a glTF colour factor (a list of numbers) has a component above 0."""
    return isinstance(factor, list) and any(isinstance(x, (int, float)) and x > 0
                                            for x in factor)


def gltf_image_uri(doc: dict, index: int) -> str | None:
    """The ``uri`` of glTF image ``index`` (a file name or a data URI), or None."""
    images = doc.get("images")
    image = images[index] if isinstance(images, list) and 0 <= index < len(images) else None
    uri = image.get("uri") if isinstance(image, dict) else None
    return uri if isinstance(uri, str) else None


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

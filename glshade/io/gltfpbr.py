"""A glTF material's metallic-roughness *texture* on glshade's Phong model: the per-texel
form of :func:`glshade.io.filematerials.pbr_material`'s mapping (docs/assets.md).

Per texel x, with B(x) the base colour texture (sRGB-decoded; 1 without one), m(x) =
metallicFactor x the metallic-roughness texture's blue channel and r(x) = roughnessFactor x its
green channel (glTF 2.0, 3.9.2):

    kd(x) = ka(x) = baseColorFactor B(x) (1 - m(x))
    ks(x) = 0.04 (1 - m(x)) + baseColorFactor B(x) m(x)

glshade has no per-texel Phong exponent, so the shininess comes from the texels' mean
roughness.  The two products are baked here, once, into maps: ``diffuse_map`` = B (1 - m)
with the material's diffuse = ambient = baseColorFactor, and ``specular_map`` = ks with
specular = 1.  From 8-bit textures they are 8-bit sRGB maps like the file's own (each product
rounded to the nearest sRGB level: a metal or paint texel, m = 1 or 0, keeps its base texel
exactly), so they cost what the file's textures cost; from a 16-bit texture, float32 linear.
Both twins sample them like any map, so GL still matches the reference; what baking changes
is where the product is filtered: a texel's product is filtered rather than the product of two
filtered texels (the same at texel centres and with nearest sampling).  A metallic-roughness
texture of another size than the base colour texture is sampled at the base texture's texel
centres (nearest).  Also baked, without such a texture: a base colour texture with 0 <
metallicFactor < 1, whose ks mixes 0.04 and the texture.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from glshade.model.material import Material
from glshade.model.texture import Texture, srgb_decode, srgb_encode

DIELECTRIC_F0 = 0.04   # glTF's specular reflectance of a non-metal


def needs_baking(base: Texture | None, mr: Texture | None, metallic: float) -> bool:
    """True when the maps of a glTF material cannot stay the file's own textures: a
    metallic-roughness texture, or a base colour texture on a partly metallic surface."""
    return mr is not None or (base is not None and 0.0 < metallic < 1.0)


def baked_pbr(material: Material, base: Texture | None, mr: Texture | None,
              factors: tuple) -> Material:
    """``material`` (from :func:`glshade.io.filematerials.pbr_material`) with the baked
    ``diffuse_map`` and ``specular_map`` of the module docstring.

    base: the base colour Texture (sRGB 8-bit, or float linear) or None; mr: the
    metallic-roughness Texture (linear) or None; factors: (baseColorFactor RGB, metallicFactor,
    roughnessFactor) as floats in [0, 1]."""
    from glshade.io.filematerials import roughness_shininess

    colour, metal_f, rough_f = np.asarray(factors[0], np.float64)[:3], factors[1], factors[2]
    template = base if base is not None else mr
    if template is None:
        raise ValueError("baked_pbr needs a base colour or a metallic-roughness texture")
    shape = template.image.shape[:2]
    b = _texels(base)[..., :3] if base is not None else np.ones(shape + (3,))
    if mr is not None:
        channels = _resampled(_texels(mr), shape)
        metal = metal_f * channels[..., 2:3]
        rough = float(np.mean(rough_f * channels[..., 1]))
    else:
        metal, rough = np.full(shape + (1,), metal_f), rough_f
    diffuse = b * (1.0 - metal)
    specular = DIELECTRIC_F0 * (1.0 - metal) + colour * b * metal

    eight_bit = all(t is None or t.image.dtype == np.uint8 for t in (base, mr))

    def texture(values: np.ndarray, what: str) -> Texture:
        name = f"{template.name} ({what}, baked)"
        if eight_bit:    # as the file's own: 8-bit sRGB, the same memory and sampling path
            texels = np.round(srgb_encode(np.clip(values, 0.0, 1.0)) * 255.0).astype(np.uint8)
            return Texture(texels, colorspace="srgb", wrap=template.wrap,
                           filter=template.filter, name=name)
        return Texture(values.astype(np.float32), colorspace="linear", wrap=template.wrap,
                       filter=template.filter, name=name)

    return replace(material, diffuse=tuple(colour), ambient=tuple(colour),
                   specular=(1.0, 1.0, 1.0), shininess=roughness_shininess(rough),
                   diffuse_map=texture(diffuse, "base (1 - metallic)"),
                   specular_map=texture(specular, "0.04 (1 - metallic) + base metallic"))


def _texels(t: Texture) -> np.ndarray:
    """(H, W, C) float64 linear values of ``t``'s texels (sRGB decoded where it is sRGB)."""
    x = np.asarray(t.image, np.float64)
    if t.image.dtype == np.uint8:
        x = x / 255.0
    if x.ndim == 2:
        x = x[..., None]
    if x.shape[2] < 3:         # grey (+ alpha): the grey is every colour channel
        x = np.concatenate([np.repeat(x[..., :1], 3, axis=2), x[..., 1:]], axis=2)
    if t.colorspace == "srgb":
        x = np.concatenate([srgb_decode(x[..., :3]), x[..., 3:]], axis=2)
    return x


def _resampled(x: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """``x`` (H, W, C) sampled at the texel centres of an image of ``shape`` (nearest)."""
    if x.shape[:2] == tuple(shape):
        return x
    rows = np.minimum(((np.arange(shape[0]) + 0.5) * x.shape[0] / shape[0]).astype(int),
                      x.shape[0] - 1)
    cols = np.minimum(((np.arange(shape[1]) + 0.5) * x.shape[1] / shape[1]).astype(int),
                      x.shape[1] - 1)
    return x[rows][:, cols]

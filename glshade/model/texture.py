"""Texture images and how they are sampled: pure data shared by both backends (no GL).

Shapes: ``image`` (H, W, C) with C = 3 or 4, row 0 = the *top* of the image as a PNG stores it;
texture coordinates (u, v) are glTF / OBJ style with v = 0 at the image's *bottom* row (the GL
convention: the GL backend uploads rows bottom-up).  Texels are uint8 (8-bit, what files hold;
sRGB colour maps are decoded by the sampler, as an SRGB8_ALPHA8 texture is in GL) or float32
(linear values, no decode).  Mip levels (trilinear filtering) are computed here, in NumPy, and
uploaded as they are, so both backends sample the same levels.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import PurePath
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from glshade.model import textureimage
from glshade.model import validate as v
from glshade.model.errors import SceneError

ColorSpace = Literal["srgb", "linear"]
Wrap = Literal["repeat", "clamp", "mirror"]
Filter = Literal["nearest", "bilinear", "trilinear"]
COLOR_SPACES: tuple[ColorSpace, ...] = ("srgb", "linear")
WRAPS: tuple[Wrap, ...] = ("repeat", "clamp", "mirror")
FILTERS: tuple[Filter, ...] = ("nearest", "bilinear", "trilinear")
MAX_TEXTURE_SIDE = textureimage.MAX_TEXTURE_SIDE   # texels per side, at most


def srgb_decode(c: np.ndarray) -> np.ndarray:
    """IEC 61966-2-1 sRGB decode of values in [0, 1] (float64)."""
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def srgb_encode(c: np.ndarray) -> np.ndarray:
    """IEC 61966-2-1 sRGB encode of linear values in [0, 1] (float64)."""
    c = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0.0031308, c * 12.92, 1.055 * c ** (1 / 2.4) - 0.055)


def _image(value: ArrayLike, field: str) -> np.ndarray:
    """(H, W, 3|4) uint8, uint16 or float32 texels; SceneError naming ``field`` otherwise."""
    arr = np.asarray(value)
    if arr.ndim == 2:
        arr = np.repeat(arr[..., None], 3, axis=2)
    if arr.ndim != 3 or arr.shape[2] not in (1, 3, 4) or 0 in arr.shape[:2]:
        hint = "; to read an image file use Texture.from_file(path)" \
            if isinstance(value, (str, PurePath)) else ""
        raise SceneError(f"{field}: expected an (H, W, 3) or (H, W, 4) image, got shape "
                         f"{arr.shape}{hint}")
    if arr.shape[2] == 1:
        arr = np.repeat(arr, 3, axis=2)
    if max(arr.shape[:2]) > MAX_TEXTURE_SIDE:
        raise SceneError(f"{field}: {arr.shape[1]}x{arr.shape[0]} texels exceeds the "
                         f"{MAX_TEXTURE_SIDE} texel side limit; downscale the image")
    if arr.dtype in (np.uint8, np.uint16):
        return np.ascontiguousarray(arr)
    if arr.dtype.kind in "iu":
        raise SceneError(f"{field}: integer texels must be uint8 (0..255) or uint16 "
                         f"(0..65535), got dtype {arr.dtype}; convert the array (e.g. "
                         "image.astype(np.uint8)), or pass float linear values")
    if arr.dtype.kind != "f":
        raise SceneError(f"{field}: expected uint8, uint16 or float texels, got dtype "
                         f"{arr.dtype}")
    out = np.ascontiguousarray(arr, dtype=np.float32)
    if not np.all(np.isfinite(out)) or np.any(out < 0):
        raise SceneError(f"{field}: float texels must be finite and >= 0")
    return out


def _sixteen_bit(image: np.ndarray, colorspace: str) -> np.ndarray:
    """float32 linear values of uint16 texels: /65535, decoded from sRGB where ``colorspace``
    is "srgb" (alpha is never decoded)."""
    x = image.astype(np.float64) / 65535.0
    if colorspace == "srgb":
        x[..., :3] = srgb_decode(x[..., :3])
    return np.ascontiguousarray(x, dtype=np.float32)


def _option(value: object, field: str, allowed: tuple[str, ...]) -> str:
    """``value`` lower-cased if it is a string (options are case-insensitive), checked
    against ``allowed`` (SceneError naming ``field``, with a did-you-mean)."""
    if isinstance(value, str) and value.lower() in allowed:
        return value.lower()
    return str(v.choice(value, field, allowed))   # raises: not one of them


@dataclass(frozen=True, eq=False, repr=False)
class Texture:
    """An image mapped onto a mesh by its texture coordinates (``Mesh.uvs``).

    Textures compare by identity, so renderers can cache their GPU copies.

    Parameters
    ----------
    image : (H, W, 3) or (H, W, 4) array_like
        Row 0 = the image's top row (as decoded from a PNG); v = 0 samples the bottom row.
        uint8 texels are 8-bit (decoded from sRGB with ``colorspace="srgb"``); uint16 texels
        are scaled by 1/65535 (and decoded from sRGB with ``colorspace="srgb"``) and stored
        as float32 linear values (``colorspace`` becomes "linear"); float texels are linear
        values (>= 0, no decode); other integer dtypes are refused.  A 2-D array is grey.
        Alpha is stored but unused (glshade draws opaque surfaces).  To read a PNG / JPEG
        file use :meth:`from_file`.
    colorspace : {"srgb", "linear"}
        (``colorspace``, ``wrap`` and ``filter`` are case-insensitive.)  How uint8
        texels encode values: "srgb" for colour maps (diffuse, specular,
        emissive; GL: an SRGB8_ALPHA8 texture, decoded per texel before filtering), "linear"
        for data such as normal maps.  Float images must be "linear".
    wrap : {"repeat", "clamp", "mirror"}
        Coordinates outside [0, 1]: GL_REPEAT, GL_CLAMP_TO_EDGE, GL_MIRRORED_REPEAT.
    filter : {"bilinear", "nearest", "trilinear"}
        (Default "bilinear".)  GL_NEAREST, GL_LINEAR, or GL_LINEAR_MIPMAP_LINEAR over
        :meth:`levels` (magnification is GL_LINEAR for both "bilinear" and "trilinear").
    name : str
        Names the texture in messages (a file name, when loaded).

    Raises
    ------
    SceneError
        A field of the wrong kind, shape or range (the message names it).
    """

    image: np.ndarray
    colorspace: ColorSpace = "srgb"
    wrap: Wrap = "repeat"
    filter: Filter = "bilinear"
    name: str = "texture"
    _levels: list = field(default_factory=list, init=False, compare=False)

    def __post_init__(self) -> None:
        image = _image(self.image, "image")
        colorspace = _option(self.colorspace, "colorspace", COLOR_SPACES)
        object.__setattr__(self, "wrap", _option(self.wrap, "wrap", WRAPS))
        object.__setattr__(self, "filter", _option(self.filter, "filter", FILTERS))
        if image.dtype == np.uint16:      # 16-bit: kept as float32 linear values
            image, colorspace = _sixteen_bit(image, colorspace), "linear"
        elif image.dtype != np.uint8 and colorspace == "srgb":
            raise SceneError("colorspace: float texels are linear values; pass "
                             "colorspace=\"linear\" (or uint8 / uint16 texels for sRGB)")
        image.setflags(write=False)
        object.__setattr__(self, "image", image)
        object.__setattr__(self, "colorspace", colorspace)
        if not isinstance(self.name, str):
            raise SceneError(f"name: expected a string, got {self.name!r}")

    @classmethod
    def from_file(cls, path: str | PurePath, colorspace: ColorSpace = "srgb",
                  wrap: Wrap = "repeat", filter: Filter = "bilinear") -> Texture:
        """The texture in a PNG or JPEG file, decoded as mesh files' maps are (8-bit, 16-bit,
        grey, grey + alpha and palette PNGs; at most ``MAX_TEXTURE_PIXELS`` texels, checked
        on the header before decoding).

        Parameters
        ----------
        path : str or Path
            The image file; the texture is named by its file name.
        colorspace, wrap, filter : str
            As for :class:`Texture` ("srgb" for colour maps, "linear" for normal maps).

        Returns
        -------
        Texture
            uint8 texels for an 8-bit file; float32 linear values for a 16-bit one.

        Raises
        ------
        SceneError
            No such file, not a PNG / JPEG, corrupt, or over the pixel budget: one line
            naming the file.
        """
        return cls(textureimage.read_texels(path), colorspace=colorspace, wrap=wrap,
                   filter=filter, name=PurePath(path).name)

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) in texels."""
        return int(self.image.shape[1]), int(self.image.shape[0])

    @property
    def eight_bit(self) -> bool:
        """True for uint8 texels (an RGBA8 or SRGB8_ALPHA8 GL texture), else RGBA32F."""
        return self.image.dtype == np.uint8

    def levels(self) -> list[np.ndarray]:
        """The mip chain, level 0 first: (H_k, W_k, 4) arrays in the stored dtype, row 0 = top,
        each half the size of the one before (floor, at least 1) down to 1x1.

        Level k+1 averages 2x2 blocks of level k (an odd last row / column is dropped), in
        linear values for sRGB texels (decoded, averaged, encoded and rounded back to 8 bits:
        what GL's glGenerateMipmap does for an sRGB texture); computed once."""
        if not self._levels:
            self._levels.append(rgba(self.image))
            while max(self._levels[-1].shape[:2]) > 1:
                self._levels.append(_half(self._levels[-1], self.colorspace == "srgb"))
        return list(self._levels)

    def __repr__(self) -> str:
        w, h = self.size
        kind = "uint8" if self.eight_bit else "float32"
        return (f"Texture({self.name!r}: {w}x{h} {kind} {self.colorspace}, wrap {self.wrap}, "
                f"{self.filter})")


def rgba(image: np.ndarray) -> np.ndarray:
    """(H, W, 4) of an (H, W, 3|4) image, alpha 1 (255) added where missing."""
    if image.shape[2] == 4:
        return image
    alpha = np.full(image.shape[:2] + (1,), 255 if image.dtype == np.uint8 else 1.0,
                    dtype=image.dtype)
    return np.ascontiguousarray(np.concatenate([image, alpha], axis=2))


def _half(level: np.ndarray, srgb: bool) -> np.ndarray:
    """The next mip level of (H, W, 4) ``level``: 2x2 box averages (an axis of length 1 is
    kept)."""
    h, w = level.shape[:2]
    x: np.ndarray = level.astype(np.float64)
    if level.dtype == np.uint8:
        x = x / 255.0
        if srgb:
            x[..., :3] = srgb_decode(x[..., :3])
    if h > 1:     # rows: pairs averaged, an odd last row dropped
        x = 0.5 * (x[0:h - h % 2:2] + x[1:h - h % 2:2])
    if w > 1:
        x = 0.5 * (x[:, 0:w - w % 2:2] + x[:, 1:w - w % 2:2])
    if level.dtype != np.uint8:
        return np.ascontiguousarray(x, dtype=np.float32)
    if srgb:
        x[..., :3] = srgb_encode(x[..., :3])
    return np.ascontiguousarray(np.rint(np.clip(x, 0, 1) * 255.0).astype(np.uint8))


def texture(value: object, field: str) -> Texture | None:
    """A Material map field: None or a :class:`Texture` (SceneError naming ``field``)."""
    if value is None or isinstance(value, Texture):
        return value
    raise SceneError(f"{field}: expected a glshade.Texture or None, got {type(value).__name__}")

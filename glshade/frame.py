"""Rendered images: linear float colour, coverage mask and depth, with lossless saving.

Conventions: arrays are (H, W, ...) with row 0 = top; pixel (r, c) samples GL window point
(c + 0.5, H - r - 0.5).  ``color`` is linear and unclamped; ``depth`` is the eye-space distance
along the viewing axis in world units (-z_eye), +inf where nothing was drawn.
"""
from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any, BinaryIO, Generic, TypeVar

import numpy as np

from glshade.model.errors import GlshadeError
from glshade.model.reprs import num, shape
from glshade.png import DEFAULT_COMPRESSION, check_compression, coverage_chunk, encode_png


def linear_to_srgb(c: np.ndarray) -> np.ndarray:
    """IEC 61966-2-1 sRGB encode of linear values in [0, 1] (NaN stays NaN)."""
    with np.errstate(invalid="ignore"):   # widening a signalling NaN raises FE_INVALID
        c = np.asarray(c, dtype=np.float64)
    c = np.clip(c, 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)


def quantize(color: np.ndarray, srgb: bool = False, bits: int = 8) -> np.ndarray:
    """Clamp to [0, 1] and quantise as llvmpipe does.

    ``rint(float32(c) * (2^bits - 1))``, round half to even, multiplied in float32 (sRGB: encode
    in float64 first; NaN -> 0).  Float32 input takes a fast path with the same results bit for
    bit: cache-sized chunks of float32 passes (linear), or an exact lookup on the float's bits
    (8-bit sRGB).

    Parameters
    ----------
    color : array_like
        Linear colour, any shape, float (values outside [0, 1] are clamped).
    srgb : bool
        sRGB-encode before quantising.
    bits : {8, 16}
        Bits per level.

    Returns
    -------
    numpy.ndarray
        uint8 (bits 8) or uint16 (bits 16) levels, shaped like ``color``.
    """
    c = np.asarray(color)
    if srgb and not (bits == 8 and c.dtype == np.float32):
        return _quantize_formula(c, srgb, bits)  # the definition; float64 sRGB of float64 c
    return _chunked(c.astype(np.float32, copy=False), bits, srgb)


def _quantize_formula(c: np.ndarray, srgb: bool, bits: int) -> np.ndarray:
    if srgb:
        c = linear_to_srgb(c)
    c = np.clip(np.nan_to_num(c.astype(np.float32), nan=0.0), 0.0, 1.0)
    return np.rint(c * np.float32((1 << bits) - 1)).astype(np.uint8 if bits == 8 else np.uint16)


_CHUNK = 1 << 16   # float32 values per pass: 256 KiB, stays in cache between passes
_MAGIC = np.float32(1 << 23)   # x + 2^23 rounds 0 <= x < 2^23 to an integer, half to even


def _chunked(c: np.ndarray, bits: int, srgb: bool) -> np.ndarray:
    """The fast path over a float32 array: the RGB view of a C-contiguous RGBA array (as GL
    frames hold) is computed on the whole RGBA block and returned as a view of it."""
    base = c.base if isinstance(c.base, np.ndarray) else None
    rgba_view = (base is not None and c.ndim == 3 and c.shape[2] == 3 and base.dtype == c.dtype
                 and base.shape == c.shape[:2] + (4,) and base.flags.c_contiguous
                 and c.strides == base.strides and c.ctypes.data == base.ctypes.data)
    src = base if base is not None and rgba_view else np.ascontiguousarray(c)
    flat = src.reshape(-1)
    out: np.ndarray = np.empty(flat.shape, np.uint8 if bits == 8 else np.uint16)
    tmp = np.empty(min(_CHUNK, flat.size), np.float32)
    kernel = _srgb8_chunk if srgb else _linear_chunk
    with np.errstate(invalid="ignore", over="ignore"):  # NaN -> 0; x * 255 -> inf -> 255
        for i in range(0, flat.size, _CHUNK):
            n = min(_CHUNK, flat.size - i)
            kernel(flat[i:i + n], out[i:i + n], tmp[:n], bits)
    out = out.reshape(src.shape)
    return out[..., :3] if rgba_view else out


def _linear_chunk(x, out, t, bits: int) -> None:
    """clip(x, 0, 1) * scale == clip(x * scale, 0, scale) in float32 (rounding is monotone);
    fmax maps NaN to 0; + 2^23 rounds half to even and leaves the level in the low bits
    (little-endian, as NumPy's views here assume)."""
    np.multiply(x, np.float32((1 << bits) - 1), out=t)
    np.fmax(t, 0, out=t)
    np.fmin(t, np.float32((1 << bits) - 1), out=t)
    t += _MAGIC
    np.copyto(out, t.view(np.uint32), casting="unsafe")  # keeps the low 8 / 16 bits


def _srgb8_chunk(x, out, t, bits: int) -> None:
    """Clamp in float32 (NaN -> 0), then the level is ``L + (low >= T)`` from one lookup on the
    float's high 16 bits, packed ``L << 17 | T`` (T: first low 16 bits reaching L + 1).
    ``+ 0`` first quiets signalling NaNs: C's fmax (NumPy's loop for short arrays and
    remainders) returns NaN for a signalling one, which fmin then clamps to 1 (level 255)."""
    np.add(x, np.float32(0), out=t)
    np.fmax(t, 0, out=t)
    np.fmin(t, np.float32(1), out=t)
    halves = t.view(np.uint16)        # little-endian: [low, high] per float
    entry = np.take(_srgb8_table(), halves[1::2])
    step = halves[0::2] >= (entry & 0x1FFFF)
    np.right_shift(entry, 17, out=entry)
    np.add(entry, step, out=entry)
    np.copyto(out, entry, casting="unsafe")


@cache
def _srgb8_table() -> np.ndarray:
    """(0x3F81,) uint32 over the high halves of floats in [0, 1]; every bucket of 65536 floats
    spans less than one sRGB level (checked), so one threshold per bucket is exact."""
    high = np.arange(0x3F81, dtype=np.uint32) << 16
    level = lambda low: _quantize_formula(
        (high | low).view(np.float32), True, 8).astype(np.uint32)
    first, last = level(np.uint32(0)), level(np.uint32(0xFFFF))
    last[-1] = first[-1]                 # 0x3F80FFFF lies beyond 1.0 (clamped away first)
    if np.any(last - first > 1):
        raise AssertionError("sRGB lookup: a bucket spans two levels")
    # bisect the first low half reaching first + 1: level(lo) == first < level(hi) or
    # hi == 0x10000 (no step in the bucket)
    lo, hi = np.zeros_like(high), np.full_like(high, 0x10000)
    for _ in range(17):
        mid = (lo + hi) // 2
        up = level(mid) > first
        hi, lo = np.where(up, mid, hi), np.where(up, lo, mid)
    return (first << 17) | hi


class CoverageFromAlpha:
    """A coverage mask not computed yet: alpha (H, W) > ``half`` (0.5 for float alpha, 128
    for uint8 levels), evaluated on first use (saves a full-frame pass per frame for callers
    that never look at the mask)."""

    def __init__(self, alpha: np.ndarray, half: float = 0.5):
        self.alpha, self.half = alpha, half


class DepthFromWindow:
    """Depth not converted yet: the depth buffer's readback ``window`` (H, W) -- float32
    window depth, or the 24-bit buffer's uint32 GL_UNSIGNED_INT readback -- and ``to_eye``
    (that readback -> eye distance, float64), applied on first access of ``frame.depth``
    (uncovered: +inf).  A frame asked for depth pays only the readback until someone reads
    it."""

    def __init__(self, window: np.ndarray, to_eye: Callable[[np.ndarray], np.ndarray]):
        self.window, self.to_eye = window, to_eye


Given = TypeVar("Given")
Stored = TypeVar("Stored")


class _ResolvedOnRead(Generic[Given, Stored]):
    """A :class:`Frame` field that may be given in a deferred form (``Given``) and becomes its
    value (``Stored``) the first time it is read, through ``resolve(frame, given)``; the result
    replaces what was given.  A field without a default is required by the dataclass."""

    def __init__(self, resolve: Callable[[Any, Given], Stored], *, optional: bool = False):
        self.resolve, self.optional = resolve, optional

    def __set_name__(self, owner: type, name: str) -> None:
        self.name, self.slot = name, "_" + name

    def __get__(self, frame: Any, owner: Any = None) -> Stored:
        if frame is None:
            if self.optional:
                return None  # type: ignore[return-value]  # the dataclass default: None
            raise AttributeError(self.name)   # no default: the dataclass requires it
        given = frame.__dict__.get(self.slot)
        value = self.resolve(frame, given)
        if value is not given:
            frame.__dict__[self.slot] = value
        return value

    def __set__(self, frame: Any, value: Given) -> None:
        frame.__dict__[self.slot] = value


def packed_rgb(color: np.ndarray) -> np.ndarray:
    """(H, W, 3) C-contiguous levels of ``color`` ((H, W, 3)): itself if contiguous; the RGB
    view of an (H, W, 4) readback (an 8-bit frame's colour) gathered with one ``np.take``
    per frame (about 3x faster than NumPy's strided copy, measured at 512² and 1024²); any
    other array copied.  The same values in every case."""
    base = color.base
    if color.flags.c_contiguous:
        return color
    h, w = color.shape[:2]
    if not (isinstance(base, np.ndarray) and base.shape == (h, w, 4) and color.shape[2] == 3
            and base.flags.c_contiguous and base.dtype == color.dtype
            and color.strides == tuple(base.itemsize * k for k in (4 * w, 4, 1))
            and color.__array_interface__["data"][0] == base.__array_interface__["data"][0]):
        return np.ascontiguousarray(color)
    rgb = np.take(base.reshape(h, 4 * w), _rgb_columns(w), axis=1)
    return rgb.reshape(h, w, 3)


@cache
def _rgb_columns(w: int) -> np.ndarray:
    """(3 W,) the byte columns of R, G, B in an RGBA row of ``w`` pixels."""
    k = np.arange(3 * w, dtype=np.intp)
    return (k // 3) * 4 + k % 3


def _coverage(frame: Any, given: Any) -> np.ndarray:
    if isinstance(given, CoverageFromAlpha):
        return given.alpha > given.half
    return given


def _eye_depth(frame: Any, given: Any) -> np.ndarray | None:
    if isinstance(given, DepthFromWindow):
        eye = given.to_eye(given.window)
        return np.where(frame.mask, eye, np.inf).astype(np.float32)
    return given


@dataclass(repr=False)
class Frame:
    """One rendered image, as :meth:`Renderer.render` and :func:`render_reference` return it.

    Attributes
    ----------
    color : (H, W, 3) numpy.ndarray
        float32 linear RGB, unclamped -- or, from ``render(..., dtype="uint8")``, uint8 levels,
        sRGB-encoded when ``srgb`` is True.
    mask : (H, W) numpy.ndarray of bool
        Coverage (the GL backend may pass a :class:`CoverageFromAlpha`; it becomes the bool
        array on first use).
    depth : (H, W) numpy.ndarray of float32 or None
        Eye-space depth in world units, +inf uncovered; None if not read.
    shading : str
        The shading asked for (``"phong"``, ``"auto"``, ...).
    backend : str
        ``"gl"`` or ``"reference"``.
    keys : tuple of VariantKey
        The variant key of each mesh drawn.
    culling : tuple of str
        Per scene mesh, "none" | "back" | "front" | "outside frustum" (not drawn), with the
        reason in parentheses where cull="auto" did not cull.
    choices : tuple of str
        With shading="auto", per drawn mesh "<shading>: <reason>"; with shading="adaptive", per
        drawn mesh how its triangles were lit.
    split : tuple of (int, int)
        With shading="adaptive", per drawn mesh (vertex-lit, fragment-lit) triangle counts.
    light_lists : tuple of TileStats
        Per tiled draw (``light_lists=``), a glshade.plan.tiles.TileStats: lights binned, tiles,
        mean and max list length.
    timings : dict of str to float
        Milliseconds per stage.
    ambiguous : (H, W) numpy.ndarray of bool or None
        The reference backend marks pixels where float32 GL may legitimately differ: shading
        within rounding of a jump of the model (the specular gate at N.L = 0, a spot cone
        edge, a vanishing interpolated normal) and depth ties with a degenerate triangle that
        has no exact depth.  Coverage is llvmpipe's exactly, so edges mark none.  None from GL.
    srgb : bool
        An 8-bit ``color`` holds sRGB-encoded levels.
    size : (int, int)
        (width, height) in pixels (a property).
    """

    color: np.ndarray
    mask: _ResolvedOnRead[np.ndarray | CoverageFromAlpha, np.ndarray] = \
        _ResolvedOnRead(_coverage)
    depth: _ResolvedOnRead[np.ndarray | DepthFromWindow | None, np.ndarray | None] = \
        _ResolvedOnRead(_eye_depth, optional=True)
    shading: str = ""
    backend: str = ""
    keys: tuple = ()
    culling: tuple = ()
    choices: tuple = ()
    split: tuple = ()
    light_lists: tuple = ()
    timings: dict = field(default_factory=dict)
    ambiguous: np.ndarray | None = None
    srgb: bool = False

    def __repr__(self) -> str:
        w, h = self.size
        covered = int(np.count_nonzero(self.mask))
        lit = self.color[self.mask] if covered else np.zeros((1, 3))
        depth = "" if self.__dict__.get("_depth") is None else ", depth read"
        ms = ", ".join(f"{k.removesuffix('_ms')} {v:.2f}" for k, v in self.timings.items())
        kind = "linear" if self.color.dtype != np.uint8 else \
            ("sRGB levels" if self.srgb else "linear levels")
        return (f"Frame({w}x{h} {self.shading or '?'} from {self.backend or '?'}: {covered:,} px "
                f"covered ({100 * covered / (w * h):.1f} %), colour {shape(self.color)} {kind} "
                f"max {num(lit.max())}{depth}, {len(self.keys)} meshes drawn"
                + (f"\n      ms: {ms}" if ms else "") + ")")

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) in pixels."""
        return self.color.shape[1], self.color.shape[0]

    def to_uint8(self, srgb: bool = False) -> np.ndarray:
        """The colour as clamped, quantised 8-bit levels (sRGB-encoded only when asked).

        An 8-bit frame returns its own levels; it cannot be re-encoded (that would round twice).

        Parameters
        ----------
        srgb : bool
            sRGB-encode (True) or keep linear levels (False).

        Returns
        -------
        (H, W, 3) numpy.ndarray of uint8

        Raises
        ------
        GlshadeError
            An 8-bit frame asked for the other encoding than it holds.
        """
        if self.color.dtype != np.uint8:
            return quantize(self.color, srgb=srgb)
        if srgb != self.srgb:
            have, want = ("sRGB", "linear") if self.srgb else ("linear", "sRGB")
            raise GlshadeError(f"srgb: this 8-bit frame holds {have} levels, {want} was asked "
                               f"for; render with srgb={srgb} (or dtype='float32')")
        return packed_rgb(self.color)

    def _levels(self, srgb: bool, bits: int) -> np.ndarray:
        if self.color.dtype == np.uint8 and bits != 8:
            raise GlshadeError(f"bits: this frame holds 8-bit colour (dtype='uint8'); render "
                               f"with dtype='float32' for {bits}-bit output")
        return self.to_uint8(srgb) if bits == 8 else quantize(self.color, srgb, bits)

    def save(self, path, srgb: bool | None = None, bits: int = 8, alpha: bool = False,
             compression: str | int = DEFAULT_COMPRESSION) -> Path:
        """Write ``.png`` (8- or 16-bit RGB) or ``.npy`` (float32 linear colour) atomically.

        The file appears complete or not at all, and an existing file is replaced only then.

        Parameters
        ----------
        path : str or Path
            The ``.png`` or ``.npy`` file; its folder must exist.
        srgb : bool or None
            None (default) writes what displays right -- a float frame sRGB-encoded, an 8-bit
            frame exactly its own levels -- with the PNG chunks of that encoding (see
            docs/colour.md); True / False ask for sRGB / linear levels (an 8-bit frame can only
            give its own).  Ignored for ``.npy``.
        bits : {8, 16}
            PNG bits per channel (16 needs a float frame).
        alpha : bool
            Add the coverage as a 4th channel (full scale covered, 0 not: RGBA PNG, (H, W, 4)
            .npy).  Without it a PNG is plain RGB (its background shows) and carries the
            coverage in a private ``glCV`` chunk that viewers ignore and :func:`glshade.diff`
            reads, so a diff of two saved frames counts the pixels a diff of the frames does.
        compression : {"fast", "small"} or int
            PNG compression: "fast" (default), "small" or a zlib level 0-9; the pixels are the
            same whichever (:mod:`glshade.png`, docs/png.md).

        Returns
        -------
        Path
            The file written.

        Raises
        ------
        GlshadeError
            An unsupported extension, ``bits`` not 8 or 16, a missing folder, ``.npy`` or 16 bits
            of an 8-bit frame, or an encoding an 8-bit frame does not hold.
        """
        if srgb is None:
            srgb = self.srgb if self.color.dtype == np.uint8 else True
        path = Path(path)
        suffix = path.suffix.lower()
        if suffix not in (".png", ".npy"):
            raise GlshadeError(f"{path}: unsupported extension {suffix!r}; use .png or .npy")
        if type(bits) is not int or bits not in (8, 16):
            raise GlshadeError(f"bits: must be 8 or 16, got {bits!r}")
        if not path.parent.is_dir():
            raise GlshadeError(f"{path}: folder {path.parent} does not exist")
        if suffix == ".npy":
            if self.color.dtype == np.uint8:
                raise GlshadeError(f"{path}: .npy holds float linear colour; this frame is "
                                   "8-bit (dtype='uint8'): render with dtype='float32'")
            color = self.color.astype(np.float32)
            if alpha:
                color = np.concatenate([color, self.mask[..., None].astype(np.float32)], -1)
            return atomic_write(path, lambda f: np.save(f, color))
        pixels = self._levels(srgb, bits)
        chunks = colour_chunks(srgb)
        if alpha:
            cover = (self.mask * ((1 << bits) - 1)).astype(pixels.dtype)
            pixels = np.concatenate([pixels, cover[..., None]], axis=-1)
        else:    # the coverage rides along where viewers ignore it (glshade diff reads it)
            chunks.append(coverage_chunk(self.mask))
        compression = check_compression(compression)
        return atomic_write(path, lambda f: _write_png(f, pixels, chunks, compression))

    def _repr_png_(self) -> bytes:
        """PNG bytes of :meth:`to_uint8` sRGB-encoded (an 8-bit frame: its own levels), with the
        matching chunk: Jupyter shows the frame as ``glshade render`` writes it (and as a
        browser shows the README pictures)."""
        import io

        buf = io.BytesIO()
        srgb = self.srgb if self.color.dtype == np.uint8 else True   # 8-bit: its own levels
        _write_png(buf, self.to_uint8(srgb), colour_chunks(srgb))
        return buf.getvalue()


def colour_chunks(srgb: bool) -> list[tuple[bytes, bytes]]:
    """The PNG chunks (tag, data) that say how pixels are encoded, so viewers show them right:
    sRGB: an ``sRGB`` chunk (perceptual intent) and the gAMA 1/2.2 fallback the PNG spec
    recommends; linear: ``gAMA`` 1.0 (stored as 100000)."""
    import struct

    if srgb:
        return [(b"sRGB", b"\x00"), (b"gAMA", struct.pack(">I", 45455))]
    return [(b"gAMA", struct.pack(">I", 100000))]


def png_info(chunks: list[tuple[bytes, bytes]]):
    """A Pillow ``PngInfo`` carrying ``chunks`` (before the image data): pass as ``pnginfo=``."""
    from PIL.PngImagePlugin import PngInfo

    info = PngInfo()
    for tag, data in chunks:
        info.add(tag, data)
    return info


def pil_png(srgb: bool) -> dict:
    """Keyword arguments for Pillow's ``Image.save`` (and matplotlib's ``pil_kwargs``): a PNG
    with the colour chunks of its encoding (sRGB or linear, see :func:`colour_chunks`)."""
    return {"format": "PNG", "pnginfo": png_info(colour_chunks(srgb))}


def _write_png(fileobj, pixels: np.ndarray, chunks=(),
               compression: str | int = DEFAULT_COMPRESSION) -> None:
    fileobj.write(encode_png(pixels, chunks, compression))


def atomic_write(path: Path, write: Callable[[BinaryIO], object], sync: bool = True) -> Path:
    """Write a file through ``write(fileobj)`` into a temporary sibling, then rename it: the
    file appears complete or not at all.  The sibling is created with mode 0o666 and the
    kernel applies the process's umask, as for any new file (mkstemp would give 0600; reading
    the umask would mean setting it, which races with other threads).  sync=False skips the
    fsync before the rename: for callers that check what they read back (the batch)."""
    import secrets  # here: hashlib, hmac and random load only when a frame is saved

    tmp = path.parent / f".{path.name}.{secrets.token_hex(6)}.tmp"
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0), 0o666)
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            if sync:
                os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path

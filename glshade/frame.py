"""Rendered images: linear float colour, coverage mask and depth, with lossless saving.

Conventions: arrays are (H, W, ...) with row 0 = top; pixel (r, c) samples GL window point
(c + 0.5, H - r - 0.5).  ``color`` is linear and unclamped; ``depth`` is the eye-space distance
along the viewing axis in world units (-z_eye), +inf where nothing was drawn.
"""
from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from glshade.model.errors import GlshadeError


def linear_to_srgb(c: np.ndarray) -> np.ndarray:
    """IEC 61966-2-1 sRGB encode of linear values in [0, 1]."""
    c = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)


def quantize(color: np.ndarray, srgb: bool = False, bits: int = 8) -> np.ndarray:
    """Clamp to [0, 1] and quantise as llvmpipe does: ``rint(float32(c) * (2^bits - 1))``,
    round half to even, multiplied in float32.  Returns uint8 (bits 8) or uint16 (bits 16)."""
    c = np.asarray(color)
    if srgb:
        c = linear_to_srgb(c)
    c = np.clip(np.nan_to_num(c.astype(np.float32), nan=0.0), 0.0, 1.0)
    scale = np.float32((1 << bits) - 1)
    return np.rint(c * scale).astype(np.uint8 if bits == 8 else np.uint16)


@dataclass
class Frame:
    """One rendered image.

    color: (H, W, 3) float32 linear RGB, unclamped -- or, from ``render(..., dtype="uint8")``,
    (H, W, 3) uint8 levels, sRGB-encoded when ``srgb`` is True.  mask: (H, W) bool coverage (the GL
    backend may pass a :class:`CoverageFromAlpha`; it becomes the bool array on first use).
    depth: (H, W) float32 eye-space depth (world units, +inf uncovered) or None if not read.
    keys: the variant key of each mesh drawn.  culling: per scene mesh, "none" | "back" |
    "front" | "outside frustum" (not drawn), with the reason in parentheses where cull="auto"
    did not cull.  choices: with shading="auto", per drawn mesh
    "<shading>: <reason>".  timings: milliseconds per stage.
    ambiguous: (H, W) bool or None; the reference backend marks pixels where float32 GL may
    legitimately differ: centres within 1/256 px of an edge of a visible triangle (sub-pixel
    snapping decides coverage) and shading within rounding of a jump of the model (the
    specular gate at N.L = 0, a spot cone edge, a vanishing interpolated normal).
    """

    color: np.ndarray
    mask: np.ndarray
    depth: np.ndarray | None = None
    shading: str = ""
    backend: str = ""
    keys: tuple = ()
    culling: tuple = ()
    choices: tuple = ()
    timings: dict = field(default_factory=dict)
    ambiguous: np.ndarray | None = None
    srgb: bool = False

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) in pixels."""
        return self.color.shape[1], self.color.shape[0]

    def to_uint8(self, srgb: bool = False) -> np.ndarray:
        """(H, W, 3) uint8, clamped and quantised (sRGB-encoded only when asked).  An 8-bit
        frame returns its own levels; it cannot be re-encoded (that would round twice)."""
        if self.color.dtype != np.uint8:
            return quantize(self.color, srgb=srgb)
        if srgb != self.srgb:
            have, want = ("sRGB", "linear") if self.srgb else ("linear", "sRGB")
            raise GlshadeError(f"srgb: this 8-bit frame holds {have} levels, {want} was asked "
                               f"for; render with srgb={srgb} (or dtype='float32')")
        return np.ascontiguousarray(self.color)

    def _levels(self, srgb: bool, bits: int) -> np.ndarray:
        if self.color.dtype == np.uint8 and bits != 8:
            raise GlshadeError(f"bits: this frame holds 8-bit colour (dtype='uint8'); render "
                               f"with dtype='float32' for {bits}-bit output")
        return self.to_uint8(srgb) if bits == 8 else quantize(self.color, srgb, bits)

    def save(self, path, srgb: bool = False, bits: int = 8, alpha: bool = False) -> Path:
        """Write ``.png`` (8- or 16-bit RGB) or ``.npy`` (float32 linear colour) atomically:
        the file appears complete or not at all, and an existing file is replaced only then.
        alpha=True adds the coverage as a 4th channel (full scale covered, 0 not: RGBA PNG,
        (H, W, 4) .npy), so the file can serve as a baseline that carries its coverage."""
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
        if alpha:
            cover = (self.mask * ((1 << bits) - 1)).astype(pixels.dtype)
            pixels = np.concatenate([pixels, cover[..., None]], axis=-1)
        return atomic_write(path, lambda f: _write_png(f, pixels))

    def _repr_png_(self) -> bytes:
        """PNG bytes of :meth:`to_uint8` (linear, like :meth:`save`): Jupyter shows the frame."""
        import io

        buf = io.BytesIO()
        _write_png(buf, self.to_uint8(self.srgb))
        return buf.getvalue()


def _write_png(fileobj, pixels: np.ndarray) -> None:
    from PIL import Image

    h, w, channels = pixels.shape
    if pixels.dtype == np.uint8:
        Image.fromarray(pixels, mode="RGBA" if channels == 4 else "RGB").save(fileobj,
                                                                              format="PNG")
        return
    # Pillow cannot write 16-bit RGB(A); write it with the standard library's zlib.
    import struct
    import zlib

    raw = b"".join(b"\x00" + pixels[r].astype(">u2").tobytes() for r in range(h))
    chunk = lambda tag, data: (struct.pack(">I", len(data)) + tag + data +  # noqa: E731
                               struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF))
    fileobj.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 16,
                                                                     2 if channels == 3 else 6,
                                                                     0, 0, 0))
                  + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


def _file_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


class CoverageFromAlpha:
    """A coverage mask not computed yet: alpha (H, W) > ``half`` (0.5 for float alpha, 128
    for uint8 levels), evaluated on first use (saves a full-frame pass per frame for callers
    that never look at the mask)."""

    def __init__(self, alpha: np.ndarray, half: float = 0.5):
        self.alpha, self.half = alpha, half


def _get_mask(frame) -> np.ndarray:
    mask = frame.__dict__["_mask"]
    if isinstance(mask, CoverageFromAlpha):
        mask = mask.alpha > mask.half
        frame.__dict__["_mask"] = mask
    return mask


def _set_mask(frame, value) -> None:
    frame.__dict__["_mask"] = value


Frame.mask = property(_get_mask, _set_mask, doc="(H, W) bool coverage.")


def atomic_write(path: Path, write) -> Path:
    """Write a file through ``write(fileobj)`` into a temporary sibling, then rename it (the
    file gets the usual umask-based permissions, not mkstemp's 0600)."""
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.chmod(tmp, _file_mode())
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path

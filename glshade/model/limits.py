"""Resource limits, checked before any GL allocation: a pixel budget per image, a triangle
budget per scene, and the memory a run needs against what the machine has.

A frame of W x H pixels costs :data:`BYTES_PER_PIXEL` bytes while it renders (an RGBA32F
colour target, a 32-bit depth target and the RGBA32F readback array), plus 20 bytes per extra
MSAA sample and 12 more when depth is read back.  ``glshade batch`` multiplies the largest
job by the number of workers and compares that with ``MemAvailable`` of ``/proc/meminfo``.
Every refusal is a :class:`LimitError` (a :class:`SceneError`: the CLI exits 2) whose message
starts with the field and names the option that raises the limit.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from glshade.model.errors import SceneError

DEFAULT_MAX_PIXELS = 8192 * 8192   # 2.4 GB per frame; llvmpipe allocates it, 16384^2 it cannot
DEFAULT_MAX_TRIANGLES = 1 << 24    # 16.8 M triangles: ~0.6 GB of vertex + index buffers
BYTES_PER_PIXEL = 16 + 4 + 16      # colour RGBA32F + depth + readback RGBA32F
BYTES_PER_SAMPLE = 16 + 4          # each MSAA sample: colour + depth
DEPTH_READBACK_BYTES = 4 + 8       # float32 window depth + float64 eye depth
MEMORY_FRACTION = 0.8              # of MemAvailable: the rest is the process's own headroom
MEMINFO = Path("/proc/meminfo")


class LimitError(SceneError):
    """A request over a resource limit; the message names the field and the option (or the
    Python argument) that raises the limit."""


@dataclass(frozen=True)
class Limits:
    """max_pixels: width x height allowed per image.  max_triangles: triangles per scene.
    The CLI options ``--max-pixels`` / ``--max-triangles`` set them; 0 means no limit."""

    max_pixels: int = DEFAULT_MAX_PIXELS
    max_triangles: int = DEFAULT_MAX_TRIANGLES

    def __post_init__(self):
        for name in ("max_pixels", "max_triangles"):
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value < 0:
                raise LimitError(f"{name}: expected a whole number >= 0 (0: no limit), "
                                 f"got {value!r}")

    def check_size(self, size, field: str = "size") -> tuple[int, int]:
        """``size`` if width x height is within the pixel budget, else LimitError."""
        w, h = (int(x) for x in size)
        if self.max_pixels and w * h > self.max_pixels:
            raise LimitError(
                f"{field}: {w}x{h} is {w * h:,} pixels, over the pixel budget of "
                f"{self.max_pixels:,} ({_side(self.max_pixels)}); each such image needs "
                f"{gb(frame_bytes((w, h)))} while it renders. Raise the budget with "
                f"--max-pixels {w * h} (Python: max_pixels=) if the machine and the GL device "
                "can hold it, or ask for a smaller size")
        return w, h

    def check_triangles(self, count: int, field: str = "meshes") -> int:
        """``count`` if within the triangle budget, else LimitError."""
        if self.max_triangles and count > self.max_triangles:
            raise LimitError(
                f"{field}: {count:,} triangles, over the triangle budget of "
                f"{self.max_triangles:,}; raise it with --max-triangles {count} (Python: "
                "max_triangles=) or use a coarser mesh")
        return count


DEFAULT_LIMITS = Limits()   # the budgets a caller gets without asking (frozen: shareable)


def _side(pixels: int) -> str:
    s = int(pixels ** 0.5)
    return f"{s}x{s}" if s * s == pixels else f"about {s}x{s}"


def frame_bytes(size, samples: int = 1, depth: bool = False) -> int:
    """Bytes one frame of ``size`` (width, height) needs while it renders and reads back."""
    w, h = (int(x) for x in size)
    per = BYTES_PER_PIXEL + (BYTES_PER_SAMPLE * samples if samples > 1 else 0)
    return w * h * (per + (DEPTH_READBACK_BYTES if depth else 0))


def gb(n: int) -> str:
    return f"{n / 1e9:.2f} GB" if n >= 1e8 else f"{n / 1e6:.1f} MB"


def mem_available(meminfo: Path | None = None) -> int | None:
    """``MemAvailable`` of ``meminfo`` (default :data:`MEMINFO`) in bytes, or None where it
    does not say (not Linux)."""
    try:
        for line in Path(meminfo or MEMINFO).read_text().splitlines():
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        return None
    return None


def check_memory(size, workers: int = 1, samples: int = 1, field: str = "size",
                 available: int | None = None, meminfo: Path | None = None) -> int:
    """Bytes ``workers`` concurrent frames of ``size`` need; LimitError if that is more than
    :data:`MEMORY_FRACTION` of ``available`` (default: MemAvailable; no check if unknown)."""
    need = workers * frame_bytes(size, samples)
    have = mem_available(meminfo) if available is None else available
    if have is not None and need > MEMORY_FRACTION * have:
        w, h = (int(x) for x in size)
        who = f"{workers} workers x " if workers > 1 else ""
        raise LimitError(
            f"{field}: {who}{w}x{h} images need {gb(need)} (colour + depth + readback) but "
            f"this machine has {gb(have)} available (MemAvailable; glshade uses at most "
            f"{MEMORY_FRACTION:.0%} of it); use fewer --workers or a smaller size")
    return need

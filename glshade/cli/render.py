"""``glshade render``: a scene file to PNG (8- or 16-bit) and/or ``.npy`` (float32 linear,
unclamped), once or as a turntable of N views with an animated GIF."""
from __future__ import annotations

import contextlib
import statistics
import sys
import time
from pathlib import Path
from typing import Any

from glshade.cli.limits import limits_from
from glshade.frame import atomic_write
from glshade.gl.renderer import Renderer
from glshade.io.outputs import UsageError, check_output, distinct
from glshade.io.studio import load_input
from glshade.model.camera import orbit
from glshade.model.limits import DEFAULT_LIMITS, Limits, check_memory
from glshade.reference.renderer import render_reference


class FrameSource:
    """Draws frames with one backend: ``draw(scene, shading) -> Frame``; ``name`` says what
    renders (the GL renderer string, or the NumPy reference)."""

    def __init__(self, draw, name: str):
        self.draw, self.name = draw, name


def check_limits(limits: Limits, sf, size, from_option: bool, samples: int = 1) -> None:
    """Refuse, before anything renders, a size over the pixel budget or the memory this
    machine has, and a scene over the triangle budget; the error names ``--size`` or the
    scene file's field, and the option that raises the limit."""
    field = "--size" if from_option else f"{sf.path}: size"
    limits.check_size(size, field)
    check_memory(size, 1, samples, field)
    limits.check_triangles(sum(m.triangle_count for m in sf.scene.meshes), f"{sf.path}: meshes")


@contextlib.contextmanager
def frame_source(backend: str, size, samples: int = 1, device: int | None = None,
                 eight_bit: bool = False, srgb: bool = False, limits: Limits = DEFAULT_LIMITS):
    """A :class:`FrameSource` for ``backend`` "gl" (one EGL context) or "reference".
    eight_bit: the outputs are 8-bit, so GL renders linear ones into an RGBA8 target (exactly
    quantize()'s levels); sRGB ones stay float and are encoded exactly when saved (GL's sRGB
    target is within 1 level only: docs/colour.md); the reference stays float too.
    limits: the pixel and triangle budgets the GL renderer enforces."""
    if backend == "reference":
        if samples != 1:
            raise UsageError("--samples: the reference backend draws aliased images only "
                             "(samples 1)")
        yield FrameSource(lambda scene, shading: render_reference(scene, shading, size),
                          "NumPy reference")
        return
    options: dict[str, Any] = {"dtype": "uint8"} if eight_bit and not srgb else {}
    with Renderer(size=size, device=device, samples=samples, max_pixels=limits.max_pixels,
                  max_triangles=limits.max_triangles) as r:
        yield FrameSource(lambda scene, shading: r.render(scene, shading, **options),
                          r.info["GL_RENDERER"])


def eight_bit_only(outs, bits: int) -> bool:
    """True when every output is an 8-bit image (no .npy, no 16-bit PNG)."""
    return bits == 8 and all(Path(o).suffix.lower() in (".png", ".gif") for o in outs)


def png_bits(bits: int | None, outs) -> int:
    """The PNG bit depth (None: 8); UsageError if ``--bits`` was given but no output is a
    PNG (a .npy frame is always float32 linear, a GIF 8-bit)."""
    if bits is not None and not any(Path(o).suffix.lower() == ".png" for o in outs):
        names = ", ".join(str(o) for o in outs[:2]) + (", ..." if len(outs) > 2 else "")
        raise UsageError(f"--bits: applies to PNG outputs only, and {names} is .npy (always "
                         "float32 linear); drop --bits, or add -o NAME.png")
    return 8 if bits is None else bits


def run(args) -> int:
    """The ``render`` command (see ``glshade render --help``)."""
    sf = load_input(args.scene, args.size, args.preset, args.shininess,
                    args.crease_angle, args.file_materials)
    size = args.size or sf.size or (512, 512)
    check_limits(limits_from(args), sf, size, bool(args.size), args.samples)
    args.shading = args.shading or sf.shading or "phong"
    if args.turntable is not None:
        return _turntable(args, sf, size)
    outs = args.output or [Path(Path(args.scene).stem + ".png")]
    outs = distinct([check_output(o, sf.inputs, (".png", ".npy"), "-o") for o in outs], "-o")
    args.bits = png_bits(args.bits, outs)
    with frame_source(args.backend, size, args.samples, args.device,
                      eight_bit_only(outs, args.bits), args.srgb,
                      limits_from(args)) as src:
        t = time.perf_counter()
        frame = src.draw(sf.scene, args.shading)
        ms = 1e3 * (time.perf_counter() - t)
    for out in outs:
        frame.save(out, srgb=args.srgb, bits=args.bits,
                   alpha=args.alpha, compression=args.compression)
    tris = sum(m.triangle_count for m in sf.scene.meshes)
    note = " (a first frame: includes compile and upload)" if args.backend == "gl" else ""
    print(f"{sf.path}: {args.shading}, {size[0]}x{size[1]}, {tris} triangles, {src.name}, "
          f"{ms:.1f} ms{note} -> {', '.join(map(str, outs))}")
    return 0


def _turntable_paths(args, sf, n: int) -> tuple[list[Path], Path]:
    out = Path(args.output[0]) if args.output else Path(Path(args.scene).stem + ".gif")
    if args.output and len(args.output) > 1:
        raise UsageError("-o: --turntable takes one output (NAME.gif, NAME.png or NAME.npy)")
    check_output(out, sf.inputs, (".gif", ".png", ".npy"), "-o")
    ext = ".png" if out.suffix.lower() == ".gif" else out.suffix
    frames = [out.with_name(f"{out.stem}_{i:03d}{ext}") for i in range(n)]
    gif = check_output(out.with_suffix(".gif"), sf.inputs, (".gif",), "-o")
    return [check_output(f, sf.inputs, (ext,), "-o") for f in frames], gif


def _turntable(args, sf, size) -> int:
    """N views around the camera target: numbered frames, an animated GIF, a time summary."""
    from tqdm import tqdm

    n = args.turntable
    if not 1 <= n <= 3600:
        raise UsageError(f"--turntable: expected a number of views in 1..3600, got {n}")
    if not 0 < args.fps <= 100:
        raise UsageError(f"--fps: expected 0 < fps <= 100, got {args.fps:g}")
    paths, gif = _turntable_paths(args, sf, n)
    args.bits = png_bits(args.bits, paths)
    times, pictures = [], []
    with frame_source(args.backend, size, args.samples, args.device,
                      eight_bit_only(paths, args.bits), args.srgb,
                      limits_from(args)) as src:
        for i in tqdm(range(n), desc="turntable", unit="frame", file=sys.stderr):
            scene = sf.scene.replace(camera=orbit(sf.scene.camera, 360.0 * i / n))
            t = time.perf_counter()
            frame = src.draw(scene, args.shading)
            times.append(1e3 * (time.perf_counter() - t))
            frame.save(paths[i], srgb=args.srgb, bits=args.bits,
                       alpha=args.alpha, compression=args.compression)
            pictures.append(frame.to_uint8(srgb=args.srgb))
    _write_gif(gif, pictures, args.fps)
    steady = times[1:] or times
    print(f"{sf.path}: turntable of {n} views, {args.shading}, {size[0]}x{size[1]}, "
          f"{src.name}: median {statistics.median(steady):.1f} ms/frame (min {min(steady):.1f},"
          f" max {max(steady):.1f}; first frame {times[0]:.1f} ms with compile and upload), "
          f"total {sum(times) / 1e3:.2f} s -> {gif}, {paths[0]} .. {paths[-1]}")
    return 0


def _write_gif(path: Path, pictures: list, fps: float) -> None:
    """An animated, looping GIF of (H, W, 3) uint8 ``pictures`` (adaptive palette each)."""
    from PIL import Image

    images = [Image.fromarray(p).quantize(colors=256) for p in pictures]
    duration = max(int(round(1000.0 / fps)), 10)
    atomic_write(path, lambda f: images[0].save(f, format="GIF", save_all=True,
                                                append_images=images[1:], duration=duration,
                                                loop=0))

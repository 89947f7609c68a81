"""Where a batch image's CPU goes, stage by stage: glshade's worker path against the
hand-written moderngl + Pillow stack, on the batch bench's manifest.

    python -m glshade.bench.batch_split [--jobs 60] [--sizes 512,1024] [-o FILE]

One process, jobs one after another (no writer thread, so every stage's CPU is its own);
process CPU time per stage, llvmpipe's rasteriser threads included, mean over the jobs after
the first three.  Stages:

* glshade (what a batch worker runs for an 8-bit PNG job): ``scene`` (the job's Scene from
  its manifest line, meshes cached), ``render`` (plan, draw into the sRGB RGBA8 target,
  readback), ``pack`` (``to_uint8``: the RGB of the readback, contiguous), ``encode``
  (:func:`glshade.png.encode_png`, the default compression), ``hash`` (SHA-256 of the bytes),
  ``write`` (the image, atomically) and ``sidecar``;
* hand-written: ``render`` (:class:`glshade.bench.raw.RawPhong`: one point light, linear
  RGBA8), ``pack`` (flip, drop alpha, ``Image.fromarray``), ``encode`` (Pillow's PNG writer
  at its defaults, to memory), ``write``;
* ``render, glshade's program by hand``: the draw and readback of glshade's own prepared
  program into the same sRGB target with no glshade code around it
  (:class:`glshade.bench.frame_profile.GlshadeProgramDraw`) -- what any stack drawing
  glshade's image pays.
"""
from __future__ import annotations

import argparse
import io
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import cast

GLSHADE_STAGES = ("scene", "render", "pack", "encode", "hash", "write", "sidecar")
RAW_STAGES = ("render", "pack", "encode", "write")
WARM = 3   # jobs left out of the means (first frame, compiles)


class _Clock:
    """Process CPU ms per named stage, accumulated over calls of :meth:`lap`."""

    def __init__(self, stages):
        self.ms: dict[str, list[float]] = {s: [] for s in stages}
        self._t = time.process_time()

    def start(self) -> None:
        self._t = time.process_time()

    def lap(self, stage: str) -> None:
        t = time.process_time()
        self.ms[stage].append(1e3 * (t - self._t))
        self._t = t

    def means(self) -> dict[str, float]:
        return {k: statistics.fmean(v[WARM:] or v) for k, v in self.ms.items()}


def glshade_split(manifest: Path) -> dict[str, float]:
    """CPU ms per stage of glshade's batch worker path over ``manifest``'s jobs (8-bit PNG;
    outputs and sidecars where the manifest puts them): the worker's own steps -- the scene
    built with a mesh cache, an 8-bit (sRGB) render, then :func:`glshade.batch.output.encode`'s
    two steps, the hash, the atomic write and the sidecar."""
    from glshade.batch import output, store
    from glshade.batch.manifest import load_manifest
    from glshade.batch.meshcache import MeshCache
    from glshade.frame import colour_chunks
    from glshade.gl.renderer import Renderer
    from glshade.io.scenefile import build_scene
    from glshade.png import DEFAULT_COMPRESSION, coverage_chunk, encode_png
    from glshade.typing import ShadingChoice

    meshes = MeshCache()
    renderers: dict[tuple, Renderer] = {}
    clock = _Clock(GLSHADE_STAGES)
    for i, job in enumerate(load_manifest(manifest)):
        if job.bits != 8 or Path(job.output).suffix.lower() != ".png":
            raise ValueError(f"{manifest}:{job.line}: the split times 8-bit PNG jobs only")
        clock.start()
        scene = build_scene(job.scene, Path(job.base) / "(job)", build=meshes.build,
                            size=tuple(job.size)).scene
        clock.lap("scene")
        size = tuple(job.size)
        r = renderers.get(size) or renderers.setdefault(size, Renderer(size=size))
        frame = r.render(scene, cast(ShadingChoice, job.shading), dtype="uint8",
                         srgb=bool(job.srgb))
        clock.lap("render")
        pixels = frame.to_uint8(bool(job.srgb))
        clock.lap("pack")
        data = encode_png(pixels, colour_chunks(bool(job.srgb)) + [coverage_chunk(frame.mask)],
                          DEFAULT_COMPRESSION)   # the coverage chunk counted with the encode
        clock.lap("encode")
        digest = output.digest(data)
        clock.lap("hash")
        Path(job.output).parent.mkdir(parents=True, exist_ok=True)
        output.write(job.output, data)
        clock.lap("write")
        store.record_done(job, 0.0, "split", sha256=digest, size=len(data))
        clock.lap("sidecar")
        if i == 0 and data != output.encode(frame, job, DEFAULT_COMPRESSION):
            raise AssertionError("the split's encode differs from the batch worker's")
    for r in renderers.values():
        r.close()
    return clock.means()


def raw_split(manifest: Path, out: Path) -> dict[str, float]:
    """CPU ms per stage of the hand-written moderngl + Pillow stack over ``manifest``."""
    import moderngl
    from PIL import Image

    from glshade.bench.batch_peers import manifest_views, view_scene
    from glshade.bench.raw import RawPhong

    size = _size(manifest)
    ctx = moderngl.create_standalone_context(backend="egl")  # type: ignore[arg-type]  # stub: dict
    clock = _Clock(RAW_STAGES)
    raw = None
    out.mkdir(parents=True, exist_ok=True)
    for view in manifest_views(manifest):
        scene = view_scene(manifest.parent, view["camera"])
        clock.start()
        if raw is None:
            raw = RawPhong(ctx, scene, (size, size), dtype="f1")
        else:
            raw.set_view(scene)
        rgba = raw.frame()
        clock.lap("render")
        image = Image.fromarray(rgba[::-1, :, :3])
        clock.lap("pack")
        buf = io.BytesIO()
        image.save(buf, format="PNG")
        clock.lap("encode")
        (out / view["name"]).write_bytes(buf.getvalue())
        clock.lap("write")
    assert raw is not None
    raw.release()
    ctx.release()
    return clock.means()


def by_hand_render(manifest: Path) -> float:
    """CPU ms of drawing and reading back glshade's own prepared program by hand (sRGB
    target), per view of ``manifest``."""
    from glshade.bench.batch_peers import manifest_views, view_scene
    from glshade.bench.frame_profile import GlshadeProgramDraw
    from glshade.gl.renderer import Renderer

    size = _size(manifest)
    times = []
    with Renderer(size=(size, size)) as r:
        for view in manifest_views(manifest):
            draw = GlshadeProgramDraw(r, view_scene(manifest.parent, view["camera"]), srgb=True)
            t = time.process_time()
            draw.frame()
            times.append(1e3 * (time.process_time() - t))
    return statistics.fmean(times[WARM:] or times)


def _size(manifest: Path) -> int:
    import json

    return int(json.loads(manifest.read_text().splitlines()[0])["size"][0])


def measure(root: Path, jobs: int, sizes) -> list[dict]:
    """Per size: {size, glshade: {stage: ms}, raw: {stage: ms}, by_hand_render: ms}."""
    from glshade.batch.bench import make_manifest

    rows = []
    for size in sizes:
        manifest = make_manifest(root / f"split{size}", jobs, size, 5)
        rows.append({"size": size, "glshade": glshade_split(manifest),
                     "raw": raw_split(manifest, root / f"r{size}"),
                     "by_hand_render": by_hand_render(manifest)})
    return rows


def report_lines(rows: list[dict], jobs: int) -> list[str]:
    """The Markdown section."""
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    out = [f"## CPU per image, stage by stage ({jobs} views each, one process, serial)", "",
           f"`python -m glshade.bench.batch_split`; process CPU ms per image (llvmpipe's "
           f"threads included), mean after the first {WARM}; load average {load} "
           f"({os.cpu_count()} CPUs).", "",
           "| size | stack | " + " | ".join(GLSHADE_STAGES) + " | total |",
           "|---:|---|" + "---:|" * (len(GLSHADE_STAGES) + 1)]
    for r in rows:
        g, w = r["glshade"], r["raw"]
        out.append(f"| {r['size']}² | glshade batch worker | "
                   + " | ".join(f"{g[s]:.2f}" for s in GLSHADE_STAGES)
                   + f" | **{sum(g.values()):.1f}** |")
        out.append(f"| {r['size']}² | hand-written moderngl + Pillow | – | "
                   + " | ".join(f"{w[s]:.2f}" for s in ("render", "pack", "encode"))
                   + f" | – | {w['write']:.2f} | – | **{sum(w.values()):.1f}** |")
        out.append(f"| {r['size']}² | glshade's program drawn by hand (sRGB) | – | "
                   f"{r['by_hand_render']:.2f} | – | – | – | – | – | – |")
    out += ["", "glshade's render draws the manifest's two lights into GL's sRGB target; the "
            "hand-written stack draws one point light into a linear target, so its render is "
            "cheaper work. The third row is glshade's image drawn with no glshade code around "
            "the draw: the floor of any stack that renders the same image on this renderer.",
            ""]
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m glshade.bench.batch_split",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("--jobs", type=int, default=60)
    ap.add_argument("--sizes", default="512,1024")
    ap.add_argument("-o", "--output", type=Path, help="append the section to this file")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="glshade-batch-split-") as tmp:
        rows = measure(Path(tmp), args.jobs, [int(s) for s in args.sizes.split(",")])
    text = "\n".join(report_lines(rows, args.jobs))
    print(text)
    if args.output:
        with open(args.output, "a", encoding="utf-8") as f:
            f.write("\n" + text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

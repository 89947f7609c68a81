"""PNG encoders on glshade's own renders: CPU time and file size per image, in one process.

    python -m glshade.bench.png [--sizes 512,1024] [-o docs/bench/png.md]

Images: 8-bit sRGB frames from the GL backend (``dtype="uint8"``, as ``glshade batch`` writes
PNGs) of three scenes -- the batch bench's gold icosphere from two random views and the
built-in scene of ``glshade compare`` (two red spheres) -- as RGB, and as RGBA with the
coverage in alpha (``frame.save(alpha=True)``).  Each candidate encodes every image several
times; the table gives the median CPU milliseconds of one encode (process time: the encoders
are single-threaded, and CPU time moves less than wall time on a shared machine) and the mean
file size.  Every PNG is decoded again with Pillow and must give the same levels (a
candidate that does not is reported as such); QOI and WebP are checked with their own
decoders.  Candidates whose package is not installed are listed as skipped.

"Sub" / "None" / "Up": the PNG row filter applied (in NumPy) before that library's deflate,
in the container of :mod:`glshade.png`.  Pillow chooses a filter per row itself; libpng
(imagecodecs, OpenCV) too.
"""
from __future__ import annotations

import argparse
import io
import statistics
import sys
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path

import numpy as np

from glshade.png import SIGNATURE, Deflate, chunk, deflater, encode_png, sub_filtered

REPEATS = 5
MIN_SECONDS = 0.3  # per candidate and image: repeat until this much CPU time, REPEATS at least


def filtered(pixels: np.ndarray, kind: str) -> np.ndarray:
    """(H, 1 + W*C) rows with PNG filter ``kind`` ("None", "Sub" or "Up") and its type byte."""
    if kind == "Sub":
        return sub_filtered(pixels)
    h = pixels.shape[0]
    rows = pixels.reshape(h, -1)
    out = np.empty((h, rows.shape[1] + 1), np.uint8)
    out[:, 0] = 0
    out[:, 1:] = rows
    if kind == "Up":
        out[1:, 0] = 2
        np.subtract(rows[1:], rows[:-1], out=out[1:, 1:])
    return out


def container(pixels: np.ndarray, kind: str, deflate: Deflate) -> bytes:
    """A PNG of 8-bit ``pixels`` whose rows use filter ``kind`` and ``deflate``."""
    import struct

    h, w, c = pixels.shape
    header = struct.pack(">IIBBBBB", w, h, 8, 2 if c == 3 else 6, 0, 0, 0)
    return b"".join([SIGNATURE, chunk(b"IHDR", header),
                     chunk(b"IDAT", deflate(filtered(pixels, kind).data)), chunk(b"IEND", b"")])


def _pillow(level: int) -> Callable:
    from PIL import Image

    def encode(p):
        buf = io.BytesIO()
        Image.fromarray(p).save(buf, format="PNG", compress_level=level)
        return buf.getvalue()
    return encode


def _webp(method: int) -> Callable:
    from PIL import Image, features

    if not features.check("webp"):
        raise ImportError("Pillow built without WebP")

    def encode(p):
        buf = io.BytesIO()
        Image.fromarray(p).save(buf, format="WEBP", lossless=True, quality=100 if method
                                else 0, method=method, exact=True)
        return buf.getvalue()
    return encode


def _zlib_like(module: str, level: int, kind: str = "Sub") -> Callable:
    fn: Deflate
    if module == "zlib":
        import zlib
        fn = lambda d: zlib.compress(d, level)
    elif module == "zlib-ng":
        from zlib_ng import zlib_ng
        fn = lambda d: zlib_ng.compress(d, level)
    elif module == "isal":
        from isal import isal_zlib
        fn = lambda d: isal_zlib.compress(d, level)
    else:
        import deflate
        fn = lambda d: bytes(deflate.zlib_compress(d, level))
    return lambda p: container(p, kind, fn)


def _opencv(level: int) -> Callable:
    import cv2

    def encode(p):  # OpenCV wants BGR(A): the conversion is part of its cost
        code = cv2.COLOR_RGB2BGR if p.shape[2] == 3 else cv2.COLOR_RGBA2BGRA
        ok, buf = cv2.imencode(".png", cv2.cvtColor(p, code), [cv2.IMWRITE_PNG_COMPRESSION,
                                                               level])
        return buf.tobytes()
    return encode


def _imagecodecs(name: str, **options) -> Callable:
    import imagecodecs

    return lambda p: getattr(imagecodecs, f"{name}_encode")(p, **options)


def _fpng() -> Callable:
    import fpng

    return fpng.from_ndarray


def _qoi() -> Callable:
    import qoi

    return qoi.encode


def _glshade(compression) -> Callable:
    from glshade.frame import colour_chunks

    chunks = colour_chunks(True)
    return lambda p: encode_png(p, chunks, compression)


Factory = Callable[[], Callable]


def candidates() -> dict[str, tuple[str, Factory]]:
    """name -> (format, factory of an encoder (H, W, C) uint8 -> bytes)."""
    out: dict[str, tuple[str, Factory]] = {}
    for level in (1, 3, 6, 9):
        out[f"Pillow {level}" + (" (glshade 0.x)" if level == 6 else "")] = (
            "png", partial(_pillow, level))
    for module, levels in (("zlib", (1, 6, 9)), ("zlib-ng", (1, 6, 9)), ("isal", (1, 2, 3)),
                           ("libdeflate", (1, 4, 6, 9, 12))):
        for level in levels:
            out[f"{module} {level} Sub"] = ("png", partial(_zlib_like, module, level))
    for kind in ("None", "Up"):
        for module, level in (("isal", 2), ("libdeflate", 6), ("libdeflate", 9)):
            out[f"{module} {level} {kind}"] = ("png", partial(_zlib_like, module, level, kind))
    out["fpng"] = ("png", _fpng)
    for level in (1, 6):
        out[f"imagecodecs libpng {level}"] = ("png", partial(_imagecodecs, "png",
                                                                 level=level))
        out[f"OpenCV {level}"] = ("png", partial(_opencv, level))
    out["imagecodecs libspng"] = ("png", partial(_imagecodecs, "spng"))
    out["QOI (qoi)"] = ("qoi", _qoi)
    for method in (0, 1, 4):
        out[f"WebP lossless, method {method}"] = ("webp", partial(_webp, method))
    for compression in ("fast", "small"):
        name = deflater(compression)[0]
        out[f"glshade {compression!r} ({name} Sub)"] = ("png", partial(_glshade, compression))
    return out


def decode(data: bytes, fmt: str) -> np.ndarray:
    """The levels of an encoded image, by Pillow (PNG, WebP) or the qoi package."""
    if fmt == "qoi":
        import qoi

        return qoi.decode(data)
    from PIL import Image

    with Image.open(io.BytesIO(data)) as im:
        return np.asarray(im)


def images(sizes) -> dict[tuple[int, str], list[np.ndarray]]:
    """{(size, "RGB" | "RGBA"): [uint8 images]} rendered on the GL backend, sRGB levels."""
    import dataclasses
    import tempfile
    from importlib.resources import files

    from glshade.batch.bench import SCENE
    from glshade.batch.sweeps import sphere
    from glshade.gl.renderer import Renderer
    from glshade.io.scenefile import load_scene

    compare = Path(str(files("glshade.compare") / "scenes" / "highlight_miss.toml"))
    out: dict[tuple[int, str], list[np.ndarray]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "gold.toml"
        path.write_text(SCENE.format(subdivisions=5))
        gold = load_scene(path).scene
    for size in sizes:
        views = sphere(gold.camera, 2, seed=0)
        scenes = [gold.replace(camera=dataclasses.replace(
            gold.camera, **{k: tuple(v) for k, v in view.items()}))  # type: ignore[arg-type]  # Vec3Like in
            for view in views]
        scenes.append(load_scene(compare, size=(size, size)).scene)
        with Renderer((size, size)) as r:
            frames = [r.render(s, "phong", dtype="uint8", srgb=True) for s in scenes]
        rgb = [np.ascontiguousarray(f.color) for f in frames]
        out[size, "RGB"] = rgb
        out[size, "RGBA"] = [np.dstack([p, (f.mask * 255).astype(np.uint8)])
                             for p, f in zip(rgb, frames, strict=True)]
    return out


def measure(encode: Callable, fmt: str, pics: list[np.ndarray]) -> dict:
    """{"ms": median CPU ms per encode, "kb": mean kB, "exact": decodes to the same levels}."""
    times, sizes, exact = [], [], True
    for p in pics:
        data = encode(p)
        exact = exact and np.array_equal(decode(data, fmt), p)
        sizes.append(len(data))
        spent, n = 0.0, 0
        while n < REPEATS or spent < MIN_SECONDS:
            t = time.process_time()
            encode(p)
            dt = time.process_time() - t
            times.append(dt)
            spent, n = spent + dt, n + 1
            if dt > MIN_SECONDS:  # a slow one: its few runs are enough
                break
    return {"ms": 1e3 * statistics.median(times), "kb": statistics.mean(sizes) / 1e3,
            "exact": exact}


def run(sizes, only=None) -> tuple[list[dict], list[str]]:
    """Rows {name, format, (size, channels): measure(...)}; and the skipped, with reasons."""
    pics = images(sizes)
    rows, skipped = [], []
    for name, (fmt, factory) in candidates().items():
        if only and not any(o.lower() in name.lower() for o in only):
            continue
        try:
            encode = factory()
        except ImportError as exc:
            skipped.append(f"{name}: {exc}")
            continue
        row: dict = {"name": name, "format": fmt}
        for key, group in pics.items():
            row[key] = measure(encode, fmt, group)
        rows.append(row)
        print(f"{name}: " + ", ".join(f"{k[0]} {k[1]} {v['ms']:.1f} ms {v['kb']:.0f} kB"
                                      for k, v in row.items() if isinstance(k, tuple)),
              file=sys.stderr)
    return rows, skipped


def report(rows: list[dict], skipped: list[str], sizes) -> str:
    """The Markdown table: per image size and channels, CPU ms and kB; ratios to Pillow 6."""
    import os

    keys = [(s, c) for s in sizes for c in ("RGB", "RGBA")]
    last = (sizes[-1], "RGB")
    base = next((r for r in rows if r["name"].startswith("Pillow 6")), None)
    out = [f"# PNG encoders on glshade's renders ({', '.join(f'{s}²' for s in sizes)})", "",
           f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.1f} at the end; "
           "Python " + sys.version.split()[0] + ". Written by `python -m glshade.bench.png`; "
           "what was chosen and why: docs/png.md.", "",
           "| encoder | " + " | ".join(f"{s}² {c} ms | kB" for s, c in keys) +
           f" | {last[0]}² RGB time vs Pillow 6 | lossless |",
           "|---|" + "---:|---:|" * len(keys) + "---:|---|"]
    for r in rows:
        cells = " | ".join(f"{r[k]['ms']:.1f} | {r[k]['kb']:.0f}" for k in keys)
        ratio = f"{r[last]['ms'] / base[last]['ms']:.3f}x" if base else "-"
        exact = "yes" if all(r[k]["exact"] for k in keys) else "**NO**"
        out.append(f"| {r['name']} | {cells} | {ratio} | {exact} |")
    out += ["", "ms: median CPU milliseconds of one encode (numpy filter and container "
            "included where the library only deflates); kB: mean file size over the three "
            "images; lossless: every file decodes to the levels encoded."]
    if skipped:
        out += ["", "Skipped (not installed here): " + "; ".join(skipped) + "."]
    return "\n".join(out) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m glshade.bench.png",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", default="512,1024", help="square image sides, comma-separated")
    ap.add_argument("--only", help="comma-separated parts of candidate names (e.g. isal,Pillow)")
    ap.add_argument("-o", "--output", type=Path, help="also write the Markdown table here")
    args = ap.parse_args(argv)
    sizes = [int(s) for s in args.sizes.split(",")]
    rows, skipped = run(sizes, args.only.split(",") if args.only else None)
    text = report(rows, skipped, sizes)
    print(text)
    if args.output:
        args.output.parent.mkdir(parents=True, exist_ok=True)
        args.output.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

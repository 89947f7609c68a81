"""What a failed snapshot leaves behind: expected, actual, heat-map, a labelled side-by-side
panel and the report, in one folder per failure; and the HTML page of all failures."""
from __future__ import annotations

import html
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from glshade.frame import Frame, atomic_write, pil_png, quantize
from glshade.io.images import read_image
from glshade.pixeldiff import DiffReport, heat_rgb
from glshade.testing.metrics import metrics_text

FONT_SIZE = 13
LINE = FONT_SIZE + 5   # caption line height, px
MARGIN = 10            # px around and between the pictures
MIN_WIDTH = 192        # pictures narrower than this are enlarged by a whole factor
# the sRGB level showing each linear level (the panel is one sRGB picture: heat colours are
# display colours, frames and baselines hold linear levels)
SRGB_OF_LINEAR = quantize(np.arange(256) / 255.0, srgb=True)


@dataclass
class Failure:
    """One failed comparison: the test, the files written, the report (None: sizes differ)."""

    nodeid: str
    name: str
    folder: Path
    files: dict
    summary: str


def write_image(image, path: Path) -> Path:
    """Write a Frame (RGBA: coverage in alpha) or an (H, W, 3 | 4) array as ``.png`` (8-bit;
    float and 16-bit values quantised; linear levels, tagged so) or ``.npy`` (float32 for
    floats), atomically."""
    if isinstance(image, Frame):
        # baselines keep the exact linear levels of a float frame (an 8-bit one: its own)
        return image.save(path, srgb=None if image.color.dtype == np.uint8 else False,
                          alpha=True)
    arr = np.asarray(image)
    if path.suffix == ".npy":
        out = arr.astype(np.float32) if arr.dtype.kind == "f" else arr
        return atomic_write(path, lambda f: np.save(f, out))
    return _write_png(path, _levels(arr))


def _levels(arr: np.ndarray) -> np.ndarray:
    """uint8 levels of an image array, its alpha (coverage) kept at full scale / 0."""
    if arr.dtype == np.uint8:
        return arr
    scale = 65535.0 if arr.dtype == np.uint16 else 1.0
    return quantize(arr.astype(np.float64) / scale)


def _write_png(path: Path, pixels: np.ndarray) -> Path:
    """An 8-bit PNG of linear levels, tagged linear (gAMA 1.0) as Frame.save tags them."""
    from PIL import Image

    mode = "RGBA" if pixels.shape[2] == 4 else "RGB"
    return atomic_write(path, lambda f: Image.fromarray(pixels, mode).save(
        f, **pil_png(srgb=False)))


def rgb_levels(image) -> np.ndarray:
    """(H, W, 3) uint8 to show: a Frame, an array or an image file."""
    if isinstance(image, Frame):
        return image.to_uint8()
    arr = read_image(image) if isinstance(image, (str, Path)) else np.asarray(image)
    return _levels(arr)[..., :3]


def write_failure(folder: Path, expected, actual, report: DiffReport | None,
                  head: list[str]) -> dict:
    """Write expected.png, actual.png (RGBA), heatmap.png, panel.png and report.txt into
    ``folder``; returns {kind: path}.  ``report`` None (sizes differ): no heat-map."""
    folder.mkdir(parents=True, exist_ok=True)
    exp, act = rgb_levels(expected), rgb_levels(actual)
    files = {"expected": _write_png(folder / "expected.png", exp),
             "actual": write_image(actual, folder / "actual.png")}
    cells = [("expected (baseline)", SRGB_OF_LINEAR[exp]), ("actual", SRGB_OF_LINEAR[act])]
    if report is not None:
        files["heatmap"] = report.heatmap(folder / "heatmap.png")
        heat = heat_rgb(report.error, int(report.error.max()), report.mask_a & ~report.mask_b,
                        report.mask_b & ~report.mask_a)
        cells.append((f"heat-map: error 0..{int(report.error.max())} levels\n"
                      "cyan: only actual covers\nmagenta: only expected", heat))
    files["panel"] = write_panel(folder / "panel.png", cells, head)
    text = "\n".join(head) + ("\n\n" + str(report) if report is not None else "") + "\n"
    files["report"] = atomic_write(folder / "report.txt", lambda f: f.write(text.encode()))
    return files


def write_panel(path: Path, cells: list[tuple[str, np.ndarray]], head: list[str]) -> Path:
    """Pictures (sRGB levels) side by side (enlarged alike, nearest neighbour, if small), a
    caption (lines split at newlines) above each and the ``head`` lines above all; ASCII text
    in Pillow's built-in font.  The PNG carries the sRGB and gAMA chunks (:func:`pil_png`)."""
    from PIL import Image, ImageDraw, ImageFont

    factor = max(1, -(-MIN_WIDTH // max(c[1].shape[1] for c in cells)))
    pics = [np.repeat(np.repeat(img, factor, 0), factor, 1) for _, img in cells]
    width = MARGIN + sum(p.shape[1] + MARGIN for p in pics)
    captions = max(c[0].count("\n") + 1 for c in cells)
    top = MARGIN + (len(head) + 1 + captions) * LINE
    canvas = Image.new("RGB", (width, top + max(p.shape[0] for p in pics) + MARGIN),
                       (255, 255, 255))
    draw, font = ImageDraw.Draw(canvas), ImageFont.load_default(size=FONT_SIZE)
    for i, text in enumerate(head):
        draw.text((MARGIN, MARGIN + i * LINE), text, fill=(20, 20, 20), font=font)
    x = MARGIN
    for (caption, _), pic in zip(cells, pics, strict=True):
        canvas.paste(Image.fromarray(pic), (x, top))
        for i, text in enumerate(caption.split("\n")):
            draw.text((x, top - (captions - i) * LINE), _fit(text, pic.shape[1], font),
                      fill=(20, 20, 20), font=font)
        x += pic.shape[1] + MARGIN
    if factor > 1:
        draw.text((MARGIN, MARGIN + len(head) * LINE), f"(pictures enlarged x{factor})",
                  fill=(90, 90, 90), font=font)
    return atomic_write(path, lambda f: canvas.save(f, **pil_png(srgb=True)))


def _fit(text: str, width: int, font) -> str:
    while len(text) > 4 and font.getlength(text) > width:
        text = text[:-4] + "..."
    return text


THUMBNAIL = 160   # px: the width of the summary page's pictures (the panels link in full)
STATUS = {"passed": "passed", "failed": "FAILED", "new": "written (new)",
          "changed": "written (changed)"}


def write_summary(path: Path, entries: list[dict]) -> Path:
    """An HTML page (no scripts, no external files) of every comparison of the run, failures
    first: status, test, baseline, a thumbnail (a failure's panel, else the baseline itself;
    links to the full pictures), the level counts and any metrics.  ``entries``: the
    :class:`glshade.testing.ledger.Ledger`'s."""
    order = {"failed": 0, "changed": 1, "new": 2, "passed": 3}
    rows = [_summary_row(e, path) for e in sorted(entries, key=lambda e: order[e["status"]])]
    failed = sum(e["status"] == "failed" for e in entries)
    page = (f"<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>glshade snapshots"
            f"</title>\n<style>td{{vertical-align:top;padding:4px 8px}} .failed{{color:#b00}}"
            f" pre{{white-space:pre-wrap}}"
            f"</style></head>\n<body>\n<h1>glshade snapshots: {failed} of {len(entries)} "
            f"failed</h1>\n<table>\n<tr><th>status</th><th>picture</th><th>test and baseline"
            f"</th></tr>\n" + "\n".join(rows) + "\n</table>\n</body></html>\n")
    path.parent.mkdir(parents=True, exist_ok=True)
    return atomic_write(path, lambda fh: fh.write(page.encode()))


def _summary_row(e: dict, page: Path) -> str:
    files = {k: Path(v) for k, v in e["files"].items()}
    baseline = Path(e["baseline"])
    picture = files.get("panel") or (baseline if baseline.suffix == ".png" else None)
    img = (f'<a href="{_rel(picture, page)}"><img src="{_rel(picture, page)}" '
           f'width="{THUMBNAIL}" alt="{html.escape(picture.name)}"></a>') if picture else ""
    links = " | ".join(f'<a href="{_rel(p, page)}">{k}</a>' for k, p in files.items())
    extra = metrics_text(e.get("metrics", {}))
    text = "\n".join(t for t in (e.get("summary", ""), extra) if t)
    status = e["status"]
    return (f'<tr class="{status}"><td>{STATUS[status]}</td><td>{img}</td><td>'
            f"<b>{html.escape(e['nodeid'])}</b><br>{html.escape(str(baseline))}"
            f"{'<br>' + links if links else ''}<pre>{html.escape(text)}</pre></td></tr>")


def _rel(target: Path, page: Path) -> str:
    import os

    return html.escape(Path(os.path.relpath(target, page.parent)).as_posix(), quote=True)

"""Smoke versions of the PNG encoder bench and the end-to-end batch peers bench (the full runs
are `make bench`): the rows come out, every candidate is lossless, the report says what was
skipped, and glshade's CPU per image counts its workers."""
import numpy as np

from glshade.bench import batch_peers
from glshade.bench import png as png_bench


def test_png_bench_measures_lossless_candidates_on_real_renders(monkeypatch):
    monkeypatch.setattr(png_bench, "MIN_SECONDS", 0.01)
    rows, skipped = png_bench.run([32], only=["Pillow 6", "glshade", "isal 2 Sub", "QOI"])
    names = [r["name"] for r in rows] + [s.split(":")[0] for s in skipped]
    assert any(n.startswith("Pillow 6") for n in names) and \
        any(n.startswith("glshade 'fast'") for n in names)
    for r in rows:
        for key in ((32, "RGB"), (32, "RGBA")):
            assert r[key]["exact"] and r[key]["kb"] > 0 and np.isfinite(r[key]["ms"])
    text = png_bench.report(rows, skipped, [32])
    assert "| Pillow 6 (glshade 0.x) |" in text and "**NO**" not in text


def test_png_bench_images_are_rgb_and_rgba_frames():
    pics = png_bench.images([24])
    assert {k: len(v) for k, v in pics.items()} == {(24, "RGB"): 3, (24, "RGBA"): 3}
    assert all(p.shape == (24, 24, 4) and p.dtype == np.uint8 for p in pics[24, "RGBA"])
    assert any(p[..., :3].any() for p in pics[24, "RGB"])       # something was drawn


def test_batch_peers_rows_for_glshade_and_the_hand_written_stack(tmp_path):
    rows = batch_peers.measure(tmp_path, 4, [32], 1, ["glshade", "raw"])
    by = {r["system"]: r for r in rows}
    assert set(by) == {"glshade", "raw"} and all("ips" in r for r in rows), rows
    assert by["glshade"]["cpu_ms"] > 0 and by["raw"]["cpu_ms"] > 0
    assert len(list((tmp_path / "raw32" / "out").glob("*.png"))) == 4
    assert len(list((tmp_path / "glshade32" / "out").glob("*.png"))) == 4
    text = batch_peers.report(rows, 4, 1)
    assert "| 32² | hand-written moderngl + Pillow |" in text

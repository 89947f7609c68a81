"""Smoke version of the peer table of ``glshade bench speed``: a few configurations,
each in its own process, at a small size; the full run is ``make bench``."""
import numpy as np

import glshade as gs
from glshade.bench import peers
from glshade.bench.raw import RawPhong


def test_peer_rows_come_from_separate_processes_and_make_a_report():
    systems = ["glshade 8-bit", "raw moderngl RGBA8", "glshade 8-bit + frame.depth",
               "glshade 8-bit sRGB"]
    rows, skipped = peers.measure([3], [64], 2, systems=systems + ["no such system"])
    assert skipped == {"no such system": skipped["no such system"]}   # a failing child: a reason
    assert "invalid choice" in skipped["no such system"]
    assert [r["system"] for r in rows] == systems
    for r in rows:
        assert r["triangles"] == 1280 and r["size"] == 64
        assert 0 < r["frame_ms"] < r["first_ms"] < 60_000 and 20 < r["rss_mb"] < 4000
        assert 0 < r["cpu_ms"] < r["first_cpu_ms"]
    text = "\n".join(peers.report_lines(rows, skipped))
    assert "| glshade 8-bit / raw RGBA8 | <= 1.10 |" in text and "ratio (cpu_ms)" in text
    assert "| sRGB write / linear 8-bit |  |" in text
    assert "1,280 @ 64²" in text and "skipped no such system" in text


def test_raw_floor_rgba8_and_msaa_match_glshade(make_renderer):
    """The raw floor draws the same image: RGBA8 within a level of glshade's 8-bit frame
    inside the silhouette (same as the existing float comparison in bench.speed)."""
    scene = gs.Scene(meshes=[gs.icosphere(3, material=gs.Material(specular=(0.4,) * 3,
                                                                   shininess=32.0))],
                     lights=[gs.PointLight(position=(2, 2, 3), attenuation=(1, 0.05, 0.01))],
                     camera=gs.Camera(eye=(0, 0, 3.2)))
    for samples in (1, 4):
        r = make_renderer((96, 96), samples=samples)
        ours = r.render(scene, dtype="uint8")
        with r.ctx as ctx:
            raw = RawPhong(ctx, scene, (96, 96), dtype="f1", samples=samples)
            img = raw.frame()[::-1, :, :3].copy()
            raw.release()
        assert img.dtype == np.uint8 and ours.mask.sum() > 2000
        report = gs.diff(ours, img, mask_b=ours.mask)
        assert report.interior.max <= 1, report

"""``glshade compare``: the panel of the default scene is exactly the frames and
``gs.diff`` it claims to show, and the default scene teaches the lesson (Gouraud misses the
coarse sphere's highlight, agrees on the fine one)."""
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import glshade as gs
from glshade.cli.main import main
from glshade.compare import shading as compare
from glshade.compare.panel import BAR_W, heat_rgb, levels_from_heat
from glshade.io.scenefile import load_scene

ASSETS = Path(__file__).resolve().parents[2] / "assets"
SIZE = (256, 160)


@pytest.fixture(scope="module")
def default_scene():
    return load_scene(compare.DEFAULT_SCENE).scene


def crop(panel, box):
    x0, y0, x1, y1 = box
    return panel[y0:y1, x0:x1]


def test_default_panel_is_the_frames_and_gs_diff(tmp_path, capsys, default_scene):
    out = tmp_path / "compare.png"
    assert main(["compare", "-o", str(out), "--size", "256x160", "--repeats", "2"]) == 0
    text = capsys.readouterr().out
    panel = np.asarray(Image.open(out).convert("RGB"))
    boxes = compare.panel_boxes(SIZE, reference=False)
    with gs.Renderer(size=SIZE) as r:
        g, p = r.render(default_scene, "gouraud"), r.render(default_scene, "phong")
    report = gs.diff(g, p, srgb=True)              # the panel's levels: sRGB by default
    top = int(report.error.max())
    np.testing.assert_array_equal(crop(panel, boxes["gouraud"]), g.to_uint8(srgb=True))
    np.testing.assert_array_equal(crop(panel, boxes["phong"]), p.to_uint8(srgb=True))
    heat = crop(panel, boxes["gouraud_vs_phong"])
    np.testing.assert_array_equal(levels_from_heat(heat, top), report.error)
    # the colour bar right of the heat-map runs from `top` (white) down to 0 (black)
    x0, y0, x1, y1 = boxes["gouraud_vs_phong"]
    bar = levels_from_heat(panel[y0:y1, x1 + 4:x1 + 4 + BAR_W], top)
    assert (bar[0] == top).all() and (bar[-1] == 0).all() and (np.diff(bar[:, 0]) <= 0).all()
    w = report.worst
    assert f"|Gouraud - Phong|: {report.figure()}" in text and report.levels == "sRGB"
    assert f"largest at (row {w['row']}, col {w['col']}) on coarse" in text
    assert "coarse (80 triangles)" in text and "fine (20480 triangles)" in text
    assert "ms/frame" in text and f"panel -> {out}" in text


def test_default_scene_shows_the_lesson(default_scene):
    c = compare.run(default_scene, SIZE, repeats=1)
    names = [m.name for m in default_scene.meshes]
    coarse = compare.region_stats(c.gouraud_vs_phong.error, c.owner == names.index("coarse"))
    fine = compare.region_stats(c.gouraud_vs_phong.error, c.owner == names.index("fine"))
    assert coarse["max"] >= 150 and coarse["over_5"] > 10.0      # the missed highlight
    assert fine["max"] <= 10 and fine["over_5"] < 0.5            # they agree
    assert c.gouraud_vs_phong.coverage_mismatches == 0
    # the largest difference is the highlight Phong shows and Gouraud misses
    w = c.gouraud_vs_phong.worst
    assert c.owner[w["row"], w["col"]] == names.index("coarse")
    assert sum(w["b"]) > sum(w["a"]) + 300


def test_reference_rows_are_the_reference_and_its_diff(tmp_path, capsys, default_scene):
    out, size = tmp_path / "ref.png", (160, 100)
    assert main(["compare", "-o", str(out), "--size", "160x100", "--reference", "--srgb",
                 "--repeats", "1"]) == 0
    text = capsys.readouterr().out
    assert "GL vs reference, gouraud (linear levels): interior max" in text
    assert "FAIL" not in text
    panel = np.asarray(Image.open(out).convert("RGB"))
    boxes = compare.panel_boxes(size, reference=True)
    with gs.Renderer(size=size) as r:
        gl = {sh: r.render(default_scene, sh) for sh in ("gouraud", "phong")}
    refs = {sh: gs.render_reference(default_scene, sh, size) for sh in gl}
    for sh in gl:
        np.testing.assert_array_equal(crop(panel, boxes[sh]), gl[sh].to_uint8(srgb=True))
        np.testing.assert_array_equal(crop(panel, boxes[f"reference {sh}"]),
                                      refs[sh].to_uint8(srgb=True))
    err = np.maximum(*(gs.diff(gl[sh], refs[sh]).error for sh in gl))
    heat = crop(panel, boxes["gl_vs_reference"])
    np.testing.assert_array_equal(levels_from_heat(heat, int(err.max())), err)
    assert err.max() <= 1


def test_heat_colours_are_diffreports(tmp_path):
    rng = np.random.default_rng(3)
    a, b = rng.random((20, 30, 3)), rng.random((20, 30, 3))
    ma, mb = rng.random((20, 30)) > 0.1, rng.random((20, 30)) > 0.1
    report = gs.diff(a, b, mask_a=ma, mask_b=mb)
    mine = heat_rgb(report.error, report.error.max(), ma & ~mb, mb & ~ma)
    theirs = np.asarray(Image.open(report.heatmap(tmp_path / "h.png")).convert("RGB"))
    np.testing.assert_array_equal(mine, theirs[:20, :30])      # beside it: its colour bar
    levels = np.arange(256).reshape(16, 16)
    np.testing.assert_array_equal(levels_from_heat(heat_rgb(levels, 255), 255), levels)


def test_compare_any_scene_file(tmp_path, capsys):
    out = tmp_path / "t.png"
    assert main(["compare", str(ASSETS / "torus.toml"), "-o", str(out), "--size", "96x64",
                 "--repeats", "1"]) == 0
    assert "4096 triangles" in capsys.readouterr().out
    boxes = compare.panel_boxes((96, 64), reference=False)
    assert Image.open(out).size[0] > boxes["gouraud_vs_phong"][2]

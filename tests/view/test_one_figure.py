"""One number per comparison: one mesh file through `glshade compare`, the `glshade view` page
(its readouts, in chromium on llvmpipe), `glshade render` + `glshade diff` of the two PNGs, and
the Python API gives the same |Gouraud - Phong| figure -- the same levels (sRGB by default,
linear when asked), the same pixels (both images cover), the same max and count -- because all
four use the same studio scene, the same defaults and the same quantisation."""
import json
import re
from pathlib import Path

import pytest
import view_helpers as vh

import glshade as gs
from glshade.cli.main import main
from glshade.io.studio import STUDIO_SIZE, studio_scene
from glshade.view import page as view_page

KNOT = Path(__file__).resolve().parents[2] / "assets" / "knot.obj"
SIZE = (96, 80)
FIGURE = re.compile(r"max (\d+) (sRGB|linear) levels over the ([\d,]+) px both images cover; "
                    r"([\d,]+) px \(")


def figure(text: str) -> tuple:
    """(max, levels, pixels both cover, pixels > 1 level) of the figure line in ``text``."""
    found = FIGURE.findall(text)
    assert len(found) == 1, text
    top, levels, pixels, over = found[0]
    return int(top), levels, int(pixels.replace(",", "")), int(over.replace(",", ""))


def test_a_mesh_file_gets_one_studio_and_one_size_everywhere():
    """view frames a mesh file as render and compare do: the studio scene, 512x512."""
    shown = view_page.load_input(KNOT)
    assert view_page.panel_size(shown.size) == STUDIO_SIZE == (512, 512)
    studio = studio_scene(KNOT).scene
    assert shown.scene.camera == studio.camera and shown.scene.lights == studio.lights
    assert shown.scene.meshes[0].material == studio.meshes[0].material


@pytest.mark.parametrize("flag", [[], ["--linear"]])
def test_compare_view_render_diff_and_the_api_give_one_figure(tmp_path, capsys, browser, flag):
    """Every default left alone (and, second, --linear / srgb=False everywhere): compare's
    printed line and its --split numbers.json, glshade diff of two plain `glshade render`
    PNGs (no --alpha: their coverage rides in the glCV chunk), glshade diff of the split
    PNGs, gs.diff / gs.assert_close of the frames and glshade view give one figure."""
    size = ["--size", f"{SIZE[0]}x{SIZE[1]}"]
    srgb = not flag
    split = tmp_path / "split"
    assert main(["compare", str(KNOT), "-o", str(tmp_path / "c.png"), "--repeats", "1",
                 "--split", str(split), *size, *flag]) == 0
    by = {"glshade compare": figure(capsys.readouterr().out)}
    gp = json.loads((split / "numbers.json").read_text())["gouraud_vs_phong"]
    by["compare --split numbers.json"] = (gp["max"], gp["levels"], gp["pixels"],
                                          gp["over_1_pixels"])
    assert figure(gp["figure"]) == by["compare --split numbers.json"]

    pngs = [tmp_path / f"{shading}.png" for shading in ("gouraud", "phong")]
    for shading, png in zip(("gouraud", "phong"), pngs, strict=True):
        assert main(["render", str(KNOT), "--shading", shading, "-o", str(png),
                     *size, *flag]) == 0
    capsys.readouterr()
    assert main(["diff", *map(str, pngs)]) in (0, 1)
    by["render + glshade diff"] = figure(capsys.readouterr().out)
    assert main(["diff", str(split / "gouraud.png"), str(split / "phong.png")]) in (0, 1)
    by["glshade diff of the split PNGs"] = figure(capsys.readouterr().out)

    levels = {} if srgb else {"srgb": False}      # the API's default is compare's
    frames = [gs.render(KNOT, shading, size=SIZE) for shading in ("gouraud", "phong")]
    rep = gs.diff(*frames, **levels)
    by["gs.diff"] = figure(rep.figure())
    assert by["gs.diff"] == (rep.covered.max, rep.levels, rep.covered.pixels,
                             rep.covered.at_2_or_more)
    try:
        gs.assert_close(*frames, **levels)
    except AssertionError as exc:
        by["gs.assert_close"] = figure(str(exc).split("\n", 1)[1])

    html = tmp_path / "view.html"
    shown = view_page.load_input(KNOT, SIZE)
    view_page.export_html(shown.scene, html, SIZE)
    page = vh.Page(browser, html.as_uri())
    try:
        got = page.js(f"glshadeView.set({{srgb: {str(srgb).lower()}}})")
        assert page.page.inner_text("#r-levels") == got["levels"]
    finally:
        page.close()
    by["glshade view"] = (got["max_levels"], got["levels"], got["covered"], got["over1"])
    print("\n" + "\n".join(f"{k}: {v}" for k, v in by.items()))
    assert "gs.assert_close" in by and len(set(by.values())) == 1, by
    top, levels_name, pixels, over = by["gs.diff"]
    assert levels_name == ("sRGB" if srgb else "linear") and pixels > 1000 and top > 1


def test_a_scene_file_without_a_size_or_camera_gets_compares_size_and_framing(tmp_path):
    """view, like render and compare, shows a scene file without ``size`` at 512x512, and
    frames one without a camera for the panels it draws."""
    toml = tmp_path / "s.toml"
    toml.write_text('[[meshes]]\nprimitive = "torus"\n[[lights]]\nkind = "directional"\n')
    shown = view_page.load_input(toml)
    assert view_page.panel_size(shown.size) == STUDIO_SIZE
    assert shown.scene.camera == gs.load_scene(toml, STUDIO_SIZE).scene.camera
    wide = view_page.load_input(toml, (300, 100))
    assert wide.scene.camera == gs.load_scene(toml, (300, 100)).scene.camera

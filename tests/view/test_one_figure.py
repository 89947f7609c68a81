"""One number per comparison: one mesh file through `glshade compare`, the `glshade view` page
(its readouts, in chromium on llvmpipe), `glshade render` + `glshade diff` of the two PNGs, and
the Python API gives the same |Gouraud - Phong| figure -- the same levels (sRGB by default,
linear when asked), the same pixels (both images cover), the same max and count -- because all
four use the same studio scene, the same defaults and the same quantisation."""
import re
from pathlib import Path

import pytest
import view_helpers as vh

import glshade as gs
from glshade.cli.main import main
from glshade.io.studio import STUDIO_SIZE, load_input, studio_scene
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
    size = ["--size", f"{SIZE[0]}x{SIZE[1]}"]
    srgb = not flag
    assert main(["compare", str(KNOT), "-o", str(tmp_path / "c.png"), "--repeats", "1",
                 *size, *flag]) == 0
    by = {"glshade compare": figure(capsys.readouterr().out)}

    pngs = [tmp_path / f"{shading}.png" for shading in ("gouraud", "phong")]
    for shading, png in zip(("gouraud", "phong"), pngs, strict=True):
        assert main(["render", str(KNOT), "--shading", shading, "--alpha", "-o", str(png),
                     *size, *flag]) == 0
    capsys.readouterr()
    assert main(["diff", *map(str, pngs)]) in (0, 1)
    by["render + glshade diff"] = figure(capsys.readouterr().out)

    scene = load_input(KNOT, SIZE).scene
    with gs.Renderer(size=SIZE) as r:
        rep = gs.diff(r.render(scene, "gouraud"), r.render(scene, "phong"), srgb=srgb)
    by["gs.diff"] = figure(rep.figure())
    assert by["gs.diff"] == (rep.covered.max, rep.levels, rep.covered.pixels,
                             rep.covered.at_2_or_more)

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
    assert len(set(by.values())) == 1, by
    top, levels, pixels, over = by["gs.diff"]
    assert levels == ("sRGB" if srgb else "linear") and pixels > 1000 and top > 1

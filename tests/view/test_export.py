"""The exported page works from file:// with the network blocked, on the repository's example
scenes, on a mesh file, and inside gs.view's notebook IFrame."""
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import view_helpers as vh

import glshade as gs
from glshade.view import page as view_page

ASSETS = Path(__file__).resolve().parents[2] / "assets"


def test_export_renders_offline_from_file(browser, default_html):
    """A fresh context, offline, every request but the file itself aborted: the page renders
    and asks for nothing else."""
    pg = vh.Page(browser, default_html.as_uri(), offline=True)
    try:
        assert pg.blocked == [] and pg.requests == [default_html.as_uri()], pg.requests
        text = default_html.read_text(encoding="utf-8")
        assert not re.search(r"""(src|href|action)\s*=\s*["']?(https?:)?//""", text)
        assert "default-src 'none'" in text      # CSP: the browser refuses any fetch anyway
        r = pg.js("glshadeView.readouts()")
        assert r["max_levels"] > 100 and r["triangles"] == 20560
        assert pg.panel("phong").mask.sum() > 5000
        assert not pg.errors(), pg.console
    finally:
        pg.close()


def synthetic_scene() -> gs.Scene:
    """What no asset has: vertex colours, an orthographic camera, two-sided lighting, an open
    mesh (a plane seen from below), schlick Fresnel under cook-torrance, spot + point lights."""
    rng = np.random.default_rng(18)
    ball = gs.icosphere(2, material=gs.Material(diffuse=0.7, specular=0.4, shininess=20))
    ball = gs.Mesh(ball.positions, ball.faces, ball.normals,
                   colors=rng.uniform(0.2, 1.0, (len(ball.positions), 3)), material=ball.material,
                   model_matrix=np.array([[0.8, 0, 0, -0.9], [0, 0.8, 0, 0], [0, 0, 0.8, 0],
                                          [0, 0, 0, 1.0]]), name="coloured")
    sheet = gs.plane(material=gs.Material(diffuse=(0.2, 0.5, 0.3), specular=0.5,
                                          roughness=0.2, fresnel="schlick"))
    sheet = gs.Mesh(sheet.positions, sheet.faces, sheet.normals, material=sheet.material,
                    model_matrix=np.array([[1.0, 0, 0, 1.1], [0, 0.2, -0.98, 0],
                                           [0, 0.98, 0.2, 0], [0, 0, 0, 1]]), name="sheet")
    return gs.Scene(meshes=[ball, sheet], two_sided=True, specular_model="cook-torrance",
                    camera=gs.Camera(eye=(0.3, 0.8, 5), projection="orthographic", height=3.2),
                    lights=[gs.SpotLight(position=(0, 3, 3), direction=(0, -1, -1), cutoff=40,
                                         attenuation=(1, 0.1, 0)),
                            gs.PointLight(position=(-3, 2, 4), intensity=0.6)])


# point, spot and directional lights, blinn, uv spheres, a cube and a plane, a mesh file read
# as `glshade view MESHFILE` (the studio scene, glshade.io.studio), and the synthetic scene above
CASES = ["materials.toml", "spotlight.json", "knot.obj", "synthetic"]


@pytest.mark.parametrize("case", CASES)
def test_scenes_match_glshade_offline(browser, tmp_path, case):
    scene = synthetic_scene() if case == "synthetic" else \
        view_page.load_input(ASSETS / case).scene
    html = view_page.export_html(scene, tmp_path / "v.html", vh.SIZE)
    pg = vh.Page(browser, html.as_uri(), offline=True)
    try:
        pg.control("flat", True)
        with gs.Renderer(size=vh.SIZE) as r:
            reps, _ = vh.compare_panels(pg, scene, r, ("flat", "gouraud", "phong"))
        print(f"\n[{case}] " + "; ".join(f"{sh}: {vh.describe(x)}" for sh, x in reps.items())
              + f"; load {pg.load_s:.2f} s")
        assert not pg.errors() and pg.blocked == [], (pg.console, pg.blocked)
        for sh, rep in reps.items():
            assert not rep.failures(vh.TOLERANCE), f"{case} {sh}:\n{rep}"
            assert rep.interior.pixels > 500, f"{case}: nothing in view"
    finally:
        pg.close()


def test_notebook_iframe_renders_the_page(browser, default_scene):
    """gs.view(scene) is IPython HTML: a sandboxed iframe whose document is the exported page;
    in chromium that frame renders and matches glshade's own readouts."""
    from IPython.display import HTML

    frame_obj = gs.view(default_scene, size=vh.SIZE)
    assert isinstance(frame_obj, HTML) and '<iframe sandbox="allow-scripts"' in frame_obj.data
    ctx = browser.new_context(device_scale_factor=1, offline=True)
    try:
        tab = ctx.new_page()
        tab.set_content(frame_obj._repr_html_())
        assert len(tab.frames) == 2 and tab.frames[1].url == "about:srcdoc"
        frame = tab.locator("iframe").element_handle().content_frame()
        vh.Page.wait_ready(frame)
        r = frame.evaluate("glshadeView.readouts()")
        # sRGB levels, the page's default (linear: 204, 4516)
        assert (r["levels"], r["max_levels"], r["over1"], r["covered"]) == \
            ("sRGB", 226, 4138, 11388)
    finally:
        ctx.close()


def test_view_without_ipython_says_what_to_install(tmp_path):
    code = ("import sys; sys.modules['IPython'] = None\n"
            "import glshade as gs\n"
            "try:\n    gs.view(gs.Scene(meshes=[gs.icosphere(1)]))\n"
            "except gs.GlshadeError as e:\n    print('ERR', e)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.stdout.startswith("ERR gs.view needs IPython") and "pip install ipython" in \
        out.stdout, out.stdout + out.stderr


def test_gs_view_is_callable_after_importing_the_tool_package():
    """Importing glshade.view.* binds the module as gs.view; calling it still works."""
    code = ("import glshade.view.page, glshade as gs\n"
            "f = gs.view(gs.Scene(meshes=[gs.icosphere(1)]), size=(64, 40))\n"
            "print(type(f).__name__, '<iframe sandbox=\"allow-scripts\"' in f.data)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.stdout.strip() == "HTML True" and not out.stderr, out.stdout + out.stderr

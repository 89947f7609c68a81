"""The `glshade view` page in headless chromium: it loads, runs glshade's own shaders, and its
Gouraud / Phong panels are glshade's GL renders (within the accuracy target; measured:
bit-identical on llvmpipe)."""
import os
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import view_helpers as vh
from PIL import Image

import glshade as gs
from glshade.gl.glsl import load_glsl, program_sources
from glshade.pixeldiff import heat_rgb
from glshade.view.shaders import desktop_body

# the README's picture: scripts/readme_images.sh sets this to docs/images/view.png
SCREENSHOT_ENV = "GLSHADE_VIEW_SCREENSHOT"


def test_loads_without_console_errors_and_has_webgl2(page):
    info = page.js("glshadeView.info")
    assert info["webgl2"] and info["float_targets"], info
    assert vh.RENDERER_MUST_CONTAIN in info["renderer"], info
    assert not [(t, m) for t, m in page.console if t in ("error", "pageerror", "warning")]
    assert page.js("glshadeView.errors") == []
    assert page.blocked == []
    print(f"\npage load {page.load_s:.2f} s; {info}")


def test_page_shaders_are_glshades_own(page):
    """Every program in the page is program_sources(prelude) from shaders/, with the ES
    header, and the page compiled them (no error above); lighting.glsl's text is in each."""
    shaders = page.js("glshadeView.shaderSources()")
    assert len(shaders) >= 12
    lighting_body = load_glsl("lighting.glsl").strip().splitlines()[-1]
    for sid, s in shaders.items():
        desktop = program_sources(s["prelude"])
        assert desktop_body(s["vertex"]) == desktop["vertex_shader"].partition("\n")[2], sid
        assert desktop_body(s["fragment"]) == desktop["fragment_shader"].partition("\n")[2], sid
        assert s["vertex"].startswith("#version 300 es\n") and lighting_body in s["fragment"]


# control steps from the default state; "orbit" sets camera and light angles directly
SETTINGS = {
    "default": [],
    "shininess-200": [("shininess", 230)],          # ns = 10^2.3
    "ks-0.35-kd-0.8": [("ks", 0.35), ("kd", 0.8)],
    "blinn-tess3": [("model", "blinn"), ("tess", "3")],
    "cook-torrance-m0.15": [("model", "cook-torrance"), ("roughness", 0.15)],
    "orbit-light": "orbit",
}


@pytest.mark.parametrize("name", list(SETTINGS))
def test_panels_match_glshade(page, view_renderer, default_scene, name):
    page.reset()
    if SETTINGS[name] == "orbit":
        page.js("glshadeView.set({yaw: 0.35, pitch: -0.2, zoom: 0.9, lyaw: -0.3, lpitch: 0.15})")
    else:
        for id_, value in SETTINGS[name]:
            page.control(id_, value)
    reps, ref = vh.compare_panels(page, default_scene, view_renderer)
    print(f"\n[{name}] " + "; ".join(f"{sh}: {vh.describe(r)}" for sh, r in reps.items()))
    for sh, rep in reps.items():
        assert not rep.failures(vh.TOLERANCE), f"{name} {sh}:\n{rep}"
        assert rep.interior.pixels > 5000      # the spheres are in view


def test_readouts_are_glshades_diff(page, view_renderer, default_scene):
    """max |G - P|, pixels over 1 level and triangles as gs.diff of glshade's two renders."""
    for steps in ([], [("shininess", 250)], [("tess", "4")]):
        page.reset()
        for id_, value in steps:
            page.control(id_, value)
        r = page.js("glshadeView.readouts()")
        ref = vh.scene_from_state(default_scene, page.js("glshadeView.state()"))
        d = gs.diff(view_renderer.render(ref, shading="gouraud"),
                    view_renderer.render(ref, shading="phong"), srgb=False)   # as reset()
        both = d.mask_a & d.mask_b
        want = (int(d.error[both].max()), int((d.error[both] > 1).sum()), int(both.sum()))
        print(f"\n{steps}: page {r['max_levels']} levels, {r['over1_percent']:.2f} % > 1 "
              f"({r['over1']} of {r['covered']} px); glshade {want}; "
              f"frame {r['frame_ms']:.1f} ms (GL {r['gl_ms']:.1f} ms)")
        assert (r["max_levels"], r["over1"], r["covered"]) == want
        assert r["triangles"] == sum(m.triangle_count for m in ref.meshes)
        assert page.page.inner_text("#r-max") == str(want[0])


def test_slider_moves_image_and_readouts_as_glshade_predicts(page, view_renderer,
                                                             default_scene):
    """Sharper lobe: Phong's image changes, and the page's max |G - P| moves the way
    glshade's own diff of the two settings says; finer spheres shrink the miss."""
    page.reset()
    before, r0 = page.panel("phong").to_uint8(), page.js("glshadeView.readouts()")
    r1 = page.control("shininess", 250)
    assert (page.panel("phong").to_uint8() != before).any()
    predicted = []                       # glshade's diff at ns = 30 and at 10^2.5
    for ns in (30.0, 10 ** 2.5):
        sc = default_scene.replace(meshes=[replace(m, material=replace(m.material, shininess=ns))
                                           for m in default_scene.meshes])
        d = gs.diff(view_renderer.render(sc, shading="gouraud"),
                    view_renderer.render(sc, shading="phong"), srgb=False)
        predicted.append(int(d.error[d.mask_a & d.mask_b].max()))
    assert (r0["max_levels"], r1["max_levels"]) == tuple(predicted)
    assert predicted[1] != predicted[0]
    r2 = page.control("tess", "5")       # both spheres fine: the miss must shrink
    assert r2["max_levels"] < r0["max_levels"] and r2["triangles"] == 2 * 20480


def test_heatmap_is_glshades(page, view_renderer, default_scene):
    """The |G - P| panel is diff.heat_rgb(error, max, only_a, only_b) of glshade's diff."""
    page.reset()
    d = gs.diff(view_renderer.render(default_scene, shading="gouraud"),
                view_renderer.render(default_scene, shading="phong"), srgb=False)
    want = heat_rgb(d.error, int(d.error.max()), d.mask_a & ~d.mask_b, d.mask_b & ~d.mask_a)
    import base64
    got = np.frombuffer(base64.b64decode(page.js("glshadeView.heat()")), np.uint8)
    assert np.array_equal(got.reshape(*want.shape[:2], 4)[..., :3], want)


def test_modes_render_and_screenshot(page, tmp_path):
    """Wireframe, flat panel, split screen and sRGB display render without errors; the
    default view with sRGB display and the wireframe is the README's screenshot
    (docs/images/view.png when $GLSHADE_VIEW_SCREENSHOT names it)."""
    page.reset()
    base = page.panel("gouraud").to_uint8()
    page.control("srgb", True)
    page.control("wire", True)
    shot = Path(os.environ.get(SCREENSHOT_ENV) or tmp_path / "view.png")
    box = page.js("(() => { const r = document.getElementById('controls')"
                  ".getBoundingClientRect(); return [r.bottom, document.getElementById("
                  "'bar-top').getBoundingClientRect().right]; })()")
    page.page.screenshot(path=str(shot), clip={"x": 0, "y": 0, "width": box[1] + 12,
                                               "height": box[0] + 12})
    with Image.open(shot) as im:        # the Phong panel as the screenshot shows it
        r = page.js("(() => { const r = document.getElementById('c-phong')"
                    ".getBoundingClientRect(); return [r.x, r.y, r.width, r.height]; })()")
        x, y = round(r[0]), round(r[1])
        shown = np.asarray(im.convert("RGB").crop((x, y, x + round(r[2]), y + round(r[3]))))
    srgb = page.panel("phong").to_uint8(srgb=True)
    wire = np.asarray(page.js("glshadeView.wireMask()"), bool).reshape(srgb.shape[:2])
    assert shown.shape == srgb.shape and 0.005 < wire.mean() < 0.5
    assert np.array_equal(shown[~wire], srgb[~wire])        # the panel is glshade's sRGB image
    assert (shown[wire] > srgb[wire]).all(axis=1).mean() > 0.9   # lines blend toward white
    for id_ in ("wire", "flat", "split", "srgb"):
        page.control(id_, True)
    assert page.panel("flat").mask.sum() > 5000
    assert np.array_equal(page.panel("gouraud").to_uint8(), base)   # overlays are display-only
    assert page.js("document.getElementById('fig-split').hidden") is False
    page.reset()
    assert not page.errors(), page.console


def test_live_input_events_rerender(page):
    """Without render(): an input event schedules a frame (requestAnimationFrame)."""
    page.reset()
    n0, r0 = page.js("glshadeView.frames()"), page.js("glshadeView.readouts()")
    page.js("""() => { const e = document.getElementById('ks'); e.value = 0.2;
                       e.dispatchEvent(new Event('input')); }""")
    vh.wait_until(page.page, f"glshadeView.frames() > {n0}")
    assert page.js("glshadeView.readouts()")["max_levels"] < r0["max_levels"]


def test_mouse_orbit_light_drag_zoom_and_divider(page, view_renderer, default_scene):
    """Real pointer input: drag orbits, shift-drag moves the light, the wheel zooms, the split
    divider follows the mouse; the panels still match glshade's render of the new state."""
    page.reset()
    box = page.page.locator("#c-phong").bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    m = page.page.mouse
    m.move(x, y)
    m.down()
    m.move(x + 30, y + 10, steps=3)
    m.up()
    page.page.keyboard.down("Shift")
    m.move(x, y)
    m.down()
    m.move(x - 20, y + 15, steps=3)
    m.up()
    page.page.keyboard.up("Shift")
    m.move(x, y)
    m.wheel(0, -120)
    vh.wait_until(page.page, "glshadeView.state().zoom < 1")
    page.js("glshadeView.render()")
    st = page.js("glshadeView.state()")
    assert st["yaw"] != 0 and st["pitch"] != 0 and st["lyaw"] != 0 and st["zoom"] < 1
    reps, _ = vh.compare_panels(page, default_scene, view_renderer)
    print("\n[mouse] " + "; ".join(f"{sh}: {vh.describe(r)}" for sh, r in reps.items()))
    for sh, rep in reps.items():
        assert not rep.failures(vh.TOLERANCE), (sh, str(rep))
    page.control("split", True)
    box = page.page.locator("#c-split").bounding_box()
    d = page.page.locator("#divider").bounding_box()
    m.move(d["x"] + d["width"] / 2, box["y"] + 20)
    m.down()
    m.move(box["x"] + 0.25 * box["width"], box["y"] + 20, steps=4)
    m.up()
    vh.wait_until(page.page, "Math.abs(glshadeView.state().divider - 0.25) < 0.03")
    page.reset()

"""Helpers of the `glshade view` browser tests (tests/view): Debian's chromium, headless,
driven by Playwright's Python package pointed at /usr/bin/chromium (no browser download).

GL path: ``--use-angle=gl-egl --ignore-gpu-blocklist``: ANGLE on Mesa llvmpipe through
surfaceless EGL (no X server), the same rasteriser and shader compiler (LLVM) as glshade's
moderngl backend, so the page's panels are held to glshade's own accuracy target.  The
renderer string is asserted, so a silent fallback to SwiftShader fails loudly.
"""
from __future__ import annotations

import base64
import os
import time
from pathlib import Path

import numpy as np
import pytest

import glshade as gs

CHROMIUM = os.environ.get("GLSHADE_CHROMIUM", "/usr/bin/chromium")
FLAGS = ["--use-angle=gl-egl", "--ignore-gpu-blocklist"]
RENDERER_MUST_CONTAIN = "llvmpipe"
SIZE = (256, 160)
# glshade's accuracy target (docs/design.md), the default Tolerance: interior <= 1 level, <= 0.05 %
# of interior pixels above 0, silhouette <= 1, coverage identical
TOLERANCE = gs.Tolerance()
FIX = ("`make system` as root installs them (scripts/setup-system.sh), or: "
       "sudo apt-get install chromium libgles2 fonts-liberation")
RESET = ("glshadeView.set({tess: 'scene', ns: null, ka: null, kd: null, ks: null, "
         "roughness: null, model: DEFAULT_MODEL, yaw: 0, pitch: 0, zoom: 1, lyaw: 0, lpitch: 0, "
         "wire: false, flat: false, split: false, srgb: false})")


def launch(playwright, executable=CHROMIUM, flags=FLAGS):
    """Chromium on the gl-egl path, or a test failure naming the step and the fix."""
    if not Path(executable).exists():
        pytest.fail(f"browser step 2 of 4 (chromium): {executable} is missing. {FIX}",
                    pytrace=False)
    try:
        return playwright.chromium.launch(executable_path=executable, headless=True, args=flags)
    except Exception as exc:  # playwright.sync_api.Error and friends
        pytest.fail(f"browser step 3 of 4 (launch): Playwright could not start {executable}: "
                    f"{str(exc).splitlines()[0]}. Check `{executable} --version` runs; {FIX}",
                    pytrace=False)


def sync_playwright():
    try:
        from playwright.sync_api import sync_playwright as start
    except ImportError:
        pytest.fail("browser step 1 of 4 (playwright): the Python package is missing; `make "
                    "test` installs it with pyproject's test extra (.venv/bin/pip install "
                    "'.[test]'). It uses the system chromium: never `playwright install`.",
                    pytrace=False)
    return start()


def wait_until(frame, expr: str, timeout: float = 10.0) -> None:
    """Poll the JavaScript expression ``expr`` until it is truthy (Playwright's
    wait_for_function evaluates strings with eval, which the page's CSP forbids)."""
    deadline = time.monotonic() + timeout
    while True:
        try:
            if frame.evaluate(expr):
                return
            why = "still false"
        except Exception as exc:   # a frame still navigating has no context yet
            why = f"not evaluable ({str(exc).splitlines()[0]})"
        if time.monotonic() > deadline:
            raise TimeoutError(f"{expr!r} {why} after {timeout} s")
        time.sleep(0.05)


class Page:
    """One loaded page with its console log; every request that is not the page's own URL
    scheme (file:// or the local server) is aborted and recorded."""

    def __init__(self, browser, url, offline=False):
        self.ctx = browser.new_context(device_scale_factor=1, offline=offline,
                                       viewport={"width": 1280, "height": 720})
        self.page = self.ctx.new_page()
        self.console, self.blocked, self.requests = [], [], []
        self.page.on("request", lambda r: self.requests.append(r.url))
        self.page.on("console", lambda m: self.console.append((m.type, m.text)))
        self.page.on("pageerror", lambda e: self.console.append(("pageerror", str(e))))
        allowed = url.split("/", 3)[:3]

        def route(r):
            if r.request.url.split("/", 3)[:3] == allowed or r.request.url.startswith("data:"):
                r.continue_()
            else:
                self.blocked.append(r.request.url)
                r.abort()
        self.page.route("**/*", route)
        t = time.perf_counter()
        self.page.goto(url)
        self.wait_ready(self.page)
        self.load_s = time.perf_counter() - t

    @staticmethod
    def wait_ready(frame):
        """Wait for the page script to finish its first frame, or fail saying WebGL2 (step 4)
        is what is missing when the page reports an error instead."""
        wait_until(frame, "(document.body && document.body.dataset.ready === '1') || "
                          "((document.getElementById('error') || {}).textContent || '')"
                          ".length > 0", timeout=60)
        err = frame.evaluate("document.getElementById('error').textContent")
        if err:
            pytest.fail(f"browser step 4 of 4 (WebGL2): the page could not render: {err}. "
                        f"Chromium needs Mesa's EGL/GLES for {' '.join(FLAGS)}; {FIX}",
                        pytrace=False)

    def js(self, expr, arg=None):
        return self.page.evaluate(expr, arg)

    def errors(self):
        return [(t, m) for t, m in self.console if t in ("error", "pageerror")]

    def reset(self):
        return self.js(RESET.replace("DEFAULT_MODEL", repr(self.js("glshadeView.defaultModel"))))

    def control(self, id_, value):
        """Move a control as a user would: set the element and fire its input event."""
        self.js("""([id, v]) => { const e = document.getElementById(id);
                  if (e.type !== 'checkbox') { e.value = v; e.dispatchEvent(new Event('input')); }
                  else { e.checked = v; e.dispatchEvent(new Event('change')); } }""", [id_, value])
        return self.js("glshadeView.render()")

    def panel(self, name) -> gs.Frame:
        """The panel's RGBA32F readback as a Frame (coverage = alpha > 0.5, like glshade)."""
        p = self.js("(n) => glshadeView.panel(n)", name)
        assert p["dtype"] == "f4", "the page fell back to an RGBA8 target"
        w, h = self.js("glshadeView.info.size")
        rgba = np.frombuffer(base64.b64decode(p["data"]), "<f4").reshape(h, w, 4)
        return gs.Frame(color=rgba[..., :3].copy(), mask=rgba[..., 3] > 0.5, shading=name,
                        backend="webgl2")

    def close(self):
        self.ctx.close()


def scene_from_state(scene, st):
    """The glshade Scene the page's current state shows: geometry, materials, camera, lights."""
    meshes = []
    for mesh, gid, m in zip(scene.meshes, st["geometries"], st["materials"], strict=True):
        mat = gs.Material(emissive=m["ke"], ambient=m["ka"], diffuse=m["kd"], specular=m["ks"],
                          shininess=m["ns"], roughness=m["roughness"], ior=m["ior"],
                          fresnel=m["fresnel"], **mesh.material.maps)
        uvs = mesh.uvs
        if gid.startswith("ico_"):
            _, radius, level = gid.split("_")
            g = gs.icosphere(int(level), radius=float(radius))
            positions, faces, normals, colors = g.positions, g.faces, g.normals, None
            uvs = None
        else:
            positions, faces, normals, colors = mesh.positions, mesh.faces, mesh.normals, \
                mesh.colors
        meshes.append(gs.Mesh(positions, faces, normals, colors=colors, uvs=uvs, material=mat,
                              model_matrix=mesh.model_matrix, name=mesh.name,
                              two_sided=mesh.two_sided))
    lights = []
    for L in st["lights"]:
        if L["kind"] == "directional":
            lights.append(gs.DirectionalLight(direction=L["direction"], intensity=L["intensity"]))
        elif L["kind"] == "point":
            lights.append(gs.PointLight(position=L["position"], intensity=L["intensity"],
                                        attenuation=L["attenuation"]))
        else:
            lights.append(gs.SpotLight(position=L["position"], direction=L["direction"],
                                       intensity=L["intensity"], attenuation=L["attenuation"],
                                       cutoff=L["cutoff"], exponent=L["exponent"]))
    cam = {k: st["camera"][k] for k in ("eye", "target", "up", "fov_y", "near", "far",
                                         "projection", "height")}
    return scene.replace(meshes=meshes, lights=lights, camera=gs.Camera(**cam),
                         specular_model=st["model"])


def compare_panels(page, scene, renderer, shadings=("gouraud", "phong")):
    """{shading: gs.diff(browser panel, glshade GL render of the page's state)}."""
    ref = scene_from_state(scene, page.js("glshadeView.state()"))
    return {sh: gs.diff(page.panel(sh), renderer.render(ref, shading=sh)) for sh in shadings}, ref


def describe(rep) -> str:
    return (f"interior max {rep.interior.max}, {rep.interior.at_1} px at 1 and "
            f"{rep.interior.at_2_or_more} >= 2 of {rep.interior.pixels}, silhouette max "
            f"{rep.silhouette.max}, coverage mismatches {rep.coverage_mismatches}, "
            f"float max {rep.float_max_interior:.3g}")

"""The `glshade view` page: one self-contained HTML file (no network fetch of any kind).

The template ``glshade/view/assets/page.html`` and the scripts ``core.js``, ``draw.js`` and
``view.js`` (joined in that order into the page's one script) ship in the wheel; the scene's
data (:func:`glshade.view.data.page_data`) is embedded as JSON.  Also the inputs the command
accepts: a scene file, a mesh file (in the studio scene of ``glshade render`` and ``glshade
compare``: :func:`glshade.io.studio.studio_scene`, at their default size), or nothing (the
built-in coarse / fine sphere pair of ``glshade compare``).
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from glshade.frame import atomic_write
from glshade.io.scenefile import load_scene
from glshade.io.studio import STUDIO_SIZE, studio_scene
from glshade.model.errors import SceneError
from glshade.model.scene import Scene
from glshade.view.data import page_data

DEFAULT_SIZE = (320, 200)
SCENE_SUFFIXES = (".toml", ".json")
MAX_PANEL = 2048
SCRIPTS = ("core.js", "draw.js", "view.js")   # one function scope, in this order


def asset(name: str) -> str:
    """Text of ``glshade/view/assets/<name>`` (package data)."""
    return (resources.files("glshade.view") / "assets" / name).read_text(encoding="utf-8")


def default_scene_path() -> Path:
    """The built-in scene of `glshade compare` (package data in glshade/compare/scenes; read
    as a file: the tools import nothing of each other)."""
    return Path(str(resources.files("glshade"))) / "compare" / "scenes" / "highlight_miss.toml"


@dataclass(frozen=True)
class ViewInput:
    """What `glshade view` shows: scene, default panel size (or None), the files it read."""

    scene: Scene
    size: tuple[int, int] | None
    inputs: tuple[Path, ...]
    title: str


def load_input(path=None, size=None) -> ViewInput:
    """A scene file (.toml / .json; its camera, if it has none, framed for panels of
    ``size``; its size, else 512x512 as ``glshade render`` and ``compare`` use), any other
    file as a mesh in the studio scene of ``glshade render`` / ``compare`` (framed for panels
    of ``size``, default theirs: :data:`glshade.io.studio.STUDIO_SIZE`), or None: the
    built-in pair."""
    if path is None:
        sf = load_scene(default_scene_path())
        return ViewInput(sf.scene, sf.size, (), "glshade view: coarse / fine spheres")
    path = Path(path)
    if path.suffix.lower() in SCENE_SUFFIXES:     # no size of its own: render's and compare's
        sf = load_scene(path, size)
        return ViewInput(sf.scene, sf.size or STUDIO_SIZE, sf.inputs,
                         f"glshade view: {path.name}")
    sf = studio_scene(path, size)
    return ViewInput(sf.scene, STUDIO_SIZE, sf.inputs, f"glshade view: {path.name}")


def panel_size(size) -> tuple[int, int]:
    """The panel size the page uses for a scene's ``size``: DEFAULT_SIZE for None; a larger
    one is scaled down to at most 512 px wide (three panels side by side fit a screen)."""
    if size is None:
        return DEFAULT_SIZE
    w, h = int(size[0]), int(size[1])
    if w > 512:
        w, h = 512, max(1, round(h * 512 / w))
    return w, h


def script_json(obj) -> str:
    """JSON that is safe inside ``<script type="application/json">`` (no ``</`` in it)."""
    return json.dumps(obj, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")


def build_html(scene: Scene, size=DEFAULT_SIZE, title: str = "glshade view") -> str:
    """The whole page as text; ``size`` = (width, height) of each panel in pixels."""
    w, h = (int(x) for x in size)
    if not (1 <= w <= MAX_PANEL and 1 <= h <= MAX_PANEL):
        raise SceneError(f"size: panels are 1..{MAX_PANEL} px a side, got {w}x{h}")
    if not scene.meshes:
        raise SceneError("meshes: the scene has no meshes; glshade view needs at least one")
    js = "\n".join(asset(name) for name in SCRIPTS)
    if "</script" in js.lower():
        raise ValueError("the page scripts must not contain '</script'")
    esc = title.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    page = asset("page.html").replace("__TITLE__", esc).replace("/*__VIEW_JS__*/", js)
    return page.replace("__GLSHADE_DATA__", script_json(page_data(scene, (w, h), title)))


def export_html(scene: Scene, path, size=DEFAULT_SIZE, title: str = "glshade view") -> Path:
    """Write the page to ``path`` atomically (a temporary sibling, then a rename)."""
    text = build_html(scene, size, title).encode("utf-8")
    return atomic_write(Path(path), lambda f: f.write(text))

"""``gs.view(scene)``: the `glshade view` page inline in a Jupyter notebook."""
from __future__ import annotations

import base64

from glshade.model.errors import GlshadeError
from glshade.model.scene import Scene
from glshade.view.page import DEFAULT_SIZE, build_html

CHROME_PX = (40, 330)   # page furniture around the panels: margins, captions, readouts, controls


class NotebookError(GlshadeError):
    """gs.view needs IPython (a Jupyter kernel) to display the page."""


def view(scene: Scene, size=DEFAULT_SIZE, title: str = "glshade view"):
    """An ``IPython.display.IFrame`` showing the exported `glshade view` page of ``scene``:
    Gouraud | Phong | |Gouraud - Phong| with the live controls; ``size`` = (width, height) of
    each panel in pixels.  The page is the one ``glshade view --export`` writes, embedded as a
    ``data:`` URL, so the notebook needs no server and the page no network.  Show it by making
    it a cell's last expression, or pass it to ``IPython.display.display``."""
    try:
        from IPython.display import IFrame
    except ImportError:
        raise NotebookError("gs.view needs IPython to display the page (pip install ipython, "
                            "or run it in Jupyter); without a notebook, use `glshade view "
                            "SCENE --export view.html` and open the file") from None
    if not isinstance(scene, Scene):
        raise NotebookError(f"gs.view: expected a glshade.Scene, got {type(scene).__name__}")
    html = build_html(scene, size, title).encode("utf-8")
    src = "data:text/html;charset=utf-8;base64," + base64.b64encode(html).decode("ascii")
    width = 3 * int(size[0]) + 24 + CHROME_PX[0]
    return IFrame(src, width=max(width, 700), height=int(size[1]) + CHROME_PX[1])

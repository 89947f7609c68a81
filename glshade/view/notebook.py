"""``gs.view(scene)``: the `glshade view` page inline in a Jupyter notebook."""
from __future__ import annotations

import html

from glshade.model.errors import GlshadeError
from glshade.model.scene import Scene
from glshade.model.validate import check_size
from glshade.view.page import DEFAULT_SIZE, build_html

CHROME_PX = (40, 330)   # page furniture around the panels: margins, captions, readouts, controls


class NotebookError(GlshadeError):
    """gs.view needs IPython (a Jupyter kernel) to display the page."""


def iframe_html(page: str, width: int, height: int) -> str:
    """A ``<div>`` with an ``<iframe>`` holding ``page`` as its ``srcdoc`` (a ``data:`` URL
    would pass Chrome's 2 MB URL limit), sandboxed to scripts only: the page runs in an opaque
    origin and cannot touch the notebook.  (The ``<div>`` keeps IPython's HTML from warning
    "Consider using IPython.display.IFrame", which has no ``srcdoc``.)"""
    return (f'<div class="glshade-view"><iframe sandbox="allow-scripts" width="{width}" '
            f'height="{height}" style="border: 0" srcdoc="{html.escape(page, quote=True)}">'
            '</iframe></div>')


def view(scene: Scene, size=DEFAULT_SIZE, title: str = "glshade view"):
    """An ``IPython.display.HTML`` iframe showing the exported `glshade view` page of ``scene``.

    Gouraud | Phong | |Gouraud - Phong| with the live controls.  The page is the one
    ``glshade view --export`` writes, so the notebook needs no server and the page no network.
    Show it by making it a cell's last expression, or pass it to ``IPython.display.display``.

    Parameters
    ----------
    scene : Scene
        The scene shown.
    size : (width, height)
        Each panel's size in pixels.
    title : str
        The page's title.

    Returns
    -------
    IPython.display.HTML

    Raises
    ------
    NotebookError
        IPython is missing, or ``scene`` is not a Scene.
    """
    try:
        from IPython.display import HTML
    except ImportError:
        raise NotebookError("gs.view needs IPython to display the page (pip install ipython, "
                            "or run it in Jupyter); without a notebook, use `glshade view "
                            "SCENE --export view.html` and open the file") from None
    if not isinstance(scene, Scene):
        raise NotebookError(f"gs.view: expected a glshade.Scene, got {type(scene).__name__}")
    size = check_size(size)                # (W, H), or N for N x N
    width = max(3 * int(size[0]) + 24 + CHROME_PX[0], 700)
    return HTML(iframe_html(build_html(scene, size, title), width, int(size[1]) + CHROME_PX[1]))

"""`glshade view`: Gouraud | Phong | |Gouraud - Phong| live in the browser (WebGL2), drawn with
glshade's own GLSL turned into GLSL ES 3.00.

* :mod:`glshade.view.shaders`: the ES conversion of ``glshade.gl.glsl.program_sources``.
* :mod:`glshade.view.data`: the JSON the page embeds (meshes, variants, lights, heat colours).
* :mod:`glshade.view.page`: the self-contained HTML page, and the command's inputs.
* :mod:`glshade.view.server`: the 127.0.0.1 server that serves only that page.
* :mod:`glshade.view.notebook`: ``gs.view(scene)``, an IFrame of the page.

``glshade/view/assets/page.html`` and the scripts ``core.js``, ``draw.js``, ``view.js`` are package
data (plain JavaScript, no build step, no library).
"""
from __future__ import annotations

import sys
import types


def view(scene, *args, **kwargs):
    """``gs.view(scene)``: the `glshade view` page of ``scene`` in a notebook.

    Gouraud | Phong | |Gouraud - Phong| with the live controls; see
    :func:`glshade.view.notebook.view`.

    Parameters
    ----------
    scene : Scene
        The scene shown.
    *args, **kwargs
        ``size``, (width, height) of each panel in pixels (default (320, 200)), and ``title``,
        the page's title, as for :func:`glshade.view.notebook.view`.

    Returns
    -------
    IPython.display.HTML
        An iframe of the exported page; show it as a cell's last expression.

    Raises
    ------
    NotebookError
        IPython is missing, or ``scene`` is not a Scene.
    """
    from glshade.view.notebook import view as notebook_view

    return notebook_view(scene, *args, **kwargs)


class _CallableModule(types.ModuleType):
    """Importing ``glshade.view.*`` binds this module as ``glshade.view``, where ``gs.view`` is
    the function; calling the module calls the function, so ``gs.view(scene)`` always works."""

    def __call__(self, scene, *args, **kwargs):
        return view(scene, *args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule

"""Exceptions raised by glshade.

Every error names what was wrong and how to fix it; none of them wraps a traceback from deep
inside NumPy or the GL driver without saying which step failed.
"""


class GlshadeError(Exception):
    """Base class of every error glshade raises on purpose."""


class SceneError(GlshadeError, ValueError):
    """Invalid scene data; the message starts with the field path, e.g.
    ``lights[2].attenuation``."""


class UnknownArgumentError(SceneError, TypeError):
    """A keyword argument that a glshade class does not take (``Material(shinines=3)``); a
    TypeError as Python's own, and a SceneError so the CLI and scene files report it."""


class EGLError(GlshadeError, RuntimeError):
    """A headless GL context could not be created; the message names the failed step and a fix."""


class ShaderError(GlshadeError, RuntimeError):
    """A GLSL program failed to compile or link; the message carries the variant key and log."""


class ClipControlError(GlshadeError, RuntimeError):
    """Reversed-Z (``Camera(depth="reversed")``) needs glClipControl and float depth, and this
    GL device lacks one; the message names what is missing and what to use instead."""


class ClosedError(GlshadeError, RuntimeError):
    """A renderer or context was used after ``close()``."""


class RenderWarning(UserWarning):
    """A frame that renders but is probably not what was meant: nothing covered (and why), no
    lights, lights that reach no mesh, a spot cone that misses every mesh. The CLI prints each
    as one line; ``--strict`` (or ``warnings.simplefilter("error", RenderWarning)``) makes
    them errors."""


def warn_at_caller(message: str, category: type[Warning]) -> None:
    """``warnings.warn(message, category)`` attributed to the first frame outside glshade: the
    user's line that called into glshade, however deep the warning is raised (the frames of
    glshade's own modules are skipped, as ``stacklevel`` would skip a fixed number)."""
    import sys
    import warnings

    frame = sys._getframe(1)
    level = 2                              # 2: warn_at_caller's caller
    while frame.f_back is not None and _inside_glshade(frame):
        frame, level = frame.f_back, level + 1
    warnings.warn(message, category, stacklevel=level)


def _inside_glshade(frame) -> bool:
    name = frame.f_globals.get("__name__") or ""
    return name == "glshade" or name.startswith("glshade.")

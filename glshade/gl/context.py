"""The headless EGL context: an explicit, closable object (no module-global default).

Creation goes step by step -- load libEGL, create the context, check the GL version -- and a
failure names the step, decodes EGL error codes and says how to fix it.
"""
from __future__ import annotations

import contextlib
import ctypes
import os
import re
import threading
from typing import TYPE_CHECKING, Any

from glshade.model.errors import ClosedError, EGLError

if TYPE_CHECKING:
    import moderngl

EGL_ERRORS = {
    0x3000: "EGL_SUCCESS", 0x3001: "EGL_NOT_INITIALIZED", 0x3002: "EGL_BAD_ACCESS",
    0x3003: "EGL_BAD_ALLOC", 0x3004: "EGL_BAD_ATTRIBUTE", 0x3005: "EGL_BAD_CONFIG",
    0x3006: "EGL_BAD_CONTEXT", 0x3007: "EGL_BAD_CURRENT_SURFACE", 0x3008: "EGL_BAD_DISPLAY",
    0x3009: "EGL_BAD_MATCH", 0x300A: "EGL_BAD_NATIVE_PIXMAP", 0x300B: "EGL_BAD_NATIVE_WINDOW",
    0x300C: "EGL_BAD_PARAMETER", 0x300D: "EGL_BAD_SURFACE", 0x300E: "EGL_CONTEXT_LOST",
}
APT_FIX = "apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri"
REQUIRED_GL = 330
_DEVICE_ENV = "GLCONTEXT_DEVICE_INDEX"
_env_lock = threading.Lock()


def _decode(message: str) -> str:
    """Append EGL code names to every 0x30XX in a driver message."""
    def name(match: re.Match) -> str:
        code = int(match.group(0), 16)
        return f"{match.group(0)} {EGL_ERRORS.get(code, 'unknown EGL code')}"
    return re.sub(r"0x30[0-9A-Fa-f]{2}", name, message)


def _check_libegl() -> None:
    try:
        ctypes.CDLL("libEGL.so.1")    # the soname first: find_library runs ldconfig (9+ ms)
        return
    except OSError:
        pass
    from ctypes.util import find_library

    try:
        ctypes.CDLL(find_library("EGL") or "libEGL.so.1")
    except OSError as exc:
        raise EGLError(f"step 'load libEGL' failed ({exc}). Install Mesa's EGL and its "
                       f"software rasteriser: {APT_FIX}") from None


@contextlib.contextmanager
def _device_env_cleared(device):
    """glcontext lets GLCONTEXT_DEVICE_INDEX beat its keyword argument; make ours win."""
    if device is None or _DEVICE_ENV not in os.environ:
        yield
        return
    with _env_lock:
        saved = os.environ.pop(_DEVICE_ENV)
        try:
            yield
        finally:
            os.environ[_DEVICE_ENV] = saved


class GLContext:
    """A moderngl context on a headless EGL device.

    device: EGL device index (int) or None for the default device.  Use as a context manager
    or call :meth:`close` (idempotent); any use after closing raises :class:`ClosedError`.
    """

    def __init__(self, device: int | None = None):
        if device is not None and (isinstance(device, bool) or not isinstance(device, int)
                                   or device < 0):
            raise EGLError(f"device: expected an EGL device index (int >= 0) or None, "
                           f"got {device!r}")
        _check_libegl()
        try:
            import moderngl
        except ImportError as exc:
            raise EGLError(f"step 'import moderngl' failed: {exc}. The GL backend needs the "
                           "moderngl package (pip install moderngl); the NumPy reference "
                           "backend works without it: render(..., backend=\"reference\")"
                           ) from None

        kwargs: dict[str, Any] = {"backend": "egl", "require": REQUIRED_GL}
        if device is not None:
            kwargs["device_index"] = device
        try:
            with _device_env_cleared(device):
                ctx = moderngl.create_standalone_context(**kwargs)
        except Exception as exc:  # glcontext raises bare Exception with the EGL step in it
            raise EGLError(self._explain(str(exc), device)) from None
        self._ctx: moderngl.Context | None = ctx
        self.device = device
        self.info = {k: ctx.info.get(k) for k in ("GL_RENDERER", "GL_VENDOR", "GL_VERSION")}
        self.info["device"] = device if device is not None else os.environ.get(_DEVICE_ENV, 0)

    @staticmethod
    def _explain(message: str, device) -> str:
        text = _decode(message)
        if "device index" in message:
            return (f"step 'choose EGL device' failed: {text}. Pass device=None or an index "
                    "below the count shown")
        if "eglGetPlatformDisplay" in message or "eglInitialize" in message:
            return (f"step 'initialise EGL display' failed: {text}. Check that Mesa's EGL "
                    f"vendor library is installed ({APT_FIX}) and that /dev/dri is readable "
                    "if a GPU is meant to be used")
        if "version" in message.lower() or "require" in message.lower():
            return (f"step 'create GL {REQUIRED_GL // 100}.{REQUIRED_GL % 100 // 10} core "
                    f"context' failed: {text}")
        return f"step 'create EGL context' failed: {text}. Fix: {APT_FIX}"

    @property
    def ctx(self) -> moderngl.Context:
        """The moderngl.Context; raises ClosedError after close()."""
        if self._ctx is None:
            raise ClosedError("the GL context is closed; create a new glshade.Renderer")
        return self._ctx

    @property
    def closed(self) -> bool:
        return self._ctx is None

    def close(self) -> None:
        """Release the context and everything created in it (safe to call twice)."""
        if self._ctx is not None:
            self._ctx.release()
            self._ctx = None

    def __enter__(self) -> GLContext:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

"""Reversed-Z plumbing that moderngl lacks: ``glClipControl`` and float32 depth storage.

moderngl (5.8 - 5.13) has no clip-control call and allocates every depth texture and
renderbuffer as GL_DEPTH_COMPONENT24, so both are done here through raw GL entry points fetched
with ``eglGetProcAddress`` (ctypes).  Mesa's eglGetProcAddress returns a dispatch stub for any
name, even one the driver lacks, so support is decided from the GL version and extension list
(:func:`clip_control_missing`), never from a null pointer.

Every call needs the context current (the Renderer calls these inside ``with ctx:``).
"""
from __future__ import annotations

import contextlib
import ctypes
from functools import cache
from typing import Any

from glshade.model.errors import ClipControlError

GL_TEXTURE_2D = 0x0DE1
GL_TEXTURE_BINDING_2D = 0x8069
GL_TEXTURE_INTERNAL_FORMAT = 0x1003
GL_RENDERBUFFER = 0x8D41
GL_RENDERBUFFER_BINDING = 0x8CA7
GL_RENDERBUFFER_INTERNAL_FORMAT = 0x8D44
GL_DEPTH_COMPONENT = 0x1902
GL_DEPTH_COMPONENT24 = 0x81A6
GL_DEPTH_COMPONENT32F = 0x8CAC
GL_FLOAT = 0x1406
GL_LOWER_LEFT = 0x8CA1
GL_NEGATIVE_ONE_TO_ONE = 0x935E
GL_ZERO_TO_ONE = 0x935F
GL_CLIP_DEPTH_MODE = 0x935D
GL_DEPTH_FUNC = 0x0B74
GL_LESS, GL_GREATER = 0x0201, 0x0204
EXTENSION = "GL_ARB_clip_control"

_u, _i, _p = ctypes.c_uint, ctypes.c_int, ctypes.c_void_p
_SIGNATURES: dict[str, tuple[Any, ...]] = {  # name: argument types (all return void)
    "glClipControl": (_u, _u),
    "glGetIntegerv": (_u, ctypes.POINTER(_i)),
    "glBindTexture": (_u, _u),
    "glTexImage2D": (_u, _i, _i, _i, _i, _i, _u, _u, _p),
    "glGetTexLevelParameteriv": (_u, _i, _u, ctypes.POINTER(_i)),
    "glBindRenderbuffer": (_u, _u),
    "glRenderbufferStorageMultisample": (_u, _i, _u, _i, _i),
    "glGetRenderbufferParameteriv": (_u, _u, ctypes.POINTER(_i)),
    "glTexParameteri": (_u, _u, _i),
}


@cache
def gl_function(name: str):
    """The GL entry point ``name`` (one of _SIGNATURES) as a ctypes function, via EGL."""
    from ctypes.util import find_library  # here: it imports subprocess and shutil, and
    #                                        standard depth never needs these entry points

    egl = ctypes.CDLL(find_library("EGL") or "libEGL.so.1")
    egl.eglGetProcAddress.restype = ctypes.c_void_p
    egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
    address = egl.eglGetProcAddress(name.encode())
    if not address:
        raise ClipControlError(f"eglGetProcAddress found no {name}; reversed-Z needs it")
    return ctypes.CFUNCTYPE(None, *_SIGNATURES[name])(address)


def clip_control_missing(ctx) -> str | None:
    """None if ``ctx`` (a moderngl.Context) has glClipControl (GL >= 4.5 or
    GL_ARB_clip_control), else a sentence saying what is missing."""
    if ctx.version_code >= 450 or EXTENSION in ctx.extensions:
        return None
    return (f"the GL device ({ctx.info.get('GL_RENDERER')}, GL {ctx.info.get('GL_VERSION')}) "
            f"has neither GL 4.5 nor {EXTENSION}")


def require_clip_control(ctx) -> None:
    """Raise :class:`ClipControlError` naming what is missing and the ways out."""
    missing = clip_control_missing(ctx)
    if missing is not None:
        raise ClipControlError(
            f"camera.depth: 'reversed' needs glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE), but "
            f"{missing}; use Camera(depth='standard') (24-bit depth: raise near instead), "
            "render with backend='reference', or use a driver with GL 4.5 (Mesa 22.3's "
            "llvmpipe has it)")


def set_zero_to_one(enabled: bool) -> None:
    """glClipControl(GL_LOWER_LEFT, ZERO_TO_ONE if enabled else NEGATIVE_ONE_TO_ONE)."""
    gl_function("glClipControl")(GL_LOWER_LEFT,
                                 GL_ZERO_TO_ONE if enabled else GL_NEGATIVE_ONE_TO_ONE)


@contextlib.contextmanager
def depth_test(ctx, reversed_z: bool):
    """Depth test on for a frame: ``less`` (standard) or, for reversed-Z, ``greater`` with
    clip control ZERO_TO_ONE, which is context-global and so is set back afterwards."""
    ctx.enable(ctx.DEPTH_TEST)
    ctx.depth_func = ">" if reversed_z else "<"
    if not reversed_z:
        yield
        return
    set_zero_to_one(True)
    try:
        yield
    finally:
        set_zero_to_one(False)


def get_integer(pname: int) -> int:
    """glGetIntegerv(pname) of the current context."""
    out = _i(0)
    gl_function("glGetIntegerv")(pname, ctypes.byref(out))
    return out.value


def texture_internal_format(texture) -> int:
    """GL_TEXTURE_INTERNAL_FORMAT of level 0 of a moderngl 2D ``texture``."""
    saved = get_integer(GL_TEXTURE_BINDING_2D)
    got = _i(0)
    gl_function("glBindTexture")(GL_TEXTURE_2D, texture.glo)
    try:
        gl_function("glGetTexLevelParameteriv")(GL_TEXTURE_2D, 0, GL_TEXTURE_INTERNAL_FORMAT,
                                                ctypes.byref(got))
    finally:
        gl_function("glBindTexture")(GL_TEXTURE_2D, saved)
    return got.value


def renderbuffer_internal_format(renderbuffer) -> int:
    """GL_RENDERBUFFER_INTERNAL_FORMAT of a moderngl ``renderbuffer``."""
    saved = get_integer(GL_RENDERBUFFER_BINDING)
    got = _i(0)
    gl_function("glBindRenderbuffer")(GL_RENDERBUFFER, renderbuffer.glo)
    try:
        gl_function("glGetRenderbufferParameteriv")(GL_RENDERBUFFER,
                                                    GL_RENDERBUFFER_INTERNAL_FORMAT,
                                                    ctypes.byref(got))
    finally:
        gl_function("glBindRenderbuffer")(GL_RENDERBUFFER, saved)
    return got.value


def make_float_depth_texture(texture) -> int:
    """Re-specify moderngl depth ``texture`` (single-sample, 2D) as GL_DEPTH_COMPONENT32F
    storage of the same size, restoring the 2D binding; returns the internal format GL
    reports (checked: ClipControlError if it is not 32F)."""
    w, h = texture.size
    saved = get_integer(GL_TEXTURE_BINDING_2D)
    gl_function("glBindTexture")(GL_TEXTURE_2D, texture.glo)
    try:
        gl_function("glTexImage2D")(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT32F, w, h, 0,
                                    GL_DEPTH_COMPONENT, GL_FLOAT, None)
    finally:
        gl_function("glBindTexture")(GL_TEXTURE_2D, saved)
    return _checked(texture_internal_format(texture), "depth texture")


def make_float_depth_renderbuffer(renderbuffer, samples: int) -> int:
    """Re-specify moderngl depth ``renderbuffer`` as ``samples``-sample 32F storage (the MSAA
    target), restoring the binding; returns the internal format GL reports (checked)."""
    w, h = renderbuffer.size
    saved = get_integer(GL_RENDERBUFFER_BINDING)
    gl_function("glBindRenderbuffer")(GL_RENDERBUFFER, renderbuffer.glo)
    try:
        gl_function("glRenderbufferStorageMultisample")(GL_RENDERBUFFER, samples,
                                                        GL_DEPTH_COMPONENT32F, w, h)
    finally:
        gl_function("glBindRenderbuffer")(GL_RENDERBUFFER, saved)
    return _checked(renderbuffer_internal_format(renderbuffer), "MSAA depth renderbuffer")


def _checked(internal_format: int, what: str) -> int:
    if internal_format != GL_DEPTH_COMPONENT32F:
        raise ClipControlError(f"the {what} is 0x{internal_format:04X} after re-specifying it "
                               f"as GL_DEPTH_COMPONENT32F (0x{GL_DEPTH_COMPONENT32F:04X}); "
                               "reversed-Z needs float depth: use Camera(depth='standard')")
    return internal_format

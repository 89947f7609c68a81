"""``glshade info``: what glshade will render with -- EGL devices, GL vendor / renderer /
version, limits, and the versions of its dependencies.  A failing EGL step is named with
its fix (missing library -> which package; no device -> what that means)."""
from __future__ import annotations

import ctypes
import ctypes.util
import sys
from ctypes import CFUNCTYPE, POINTER, byref, c_char_p, c_int, c_uint, c_void_p
from importlib import metadata

from glshade.gl.clip_control import clip_control_missing
from glshade.gl.context import APT_FIX, GLContext
from glshade.model.errors import EGLError
from glshade.model.limits import DEFAULT_MAX_PIXELS

EGL_EXTENSIONS = 0x3055
EGL_DRM_DEVICE_FILE_EXT = 0x3233
DEPENDENCIES = ("numpy", "moderngl", "glcontext", "trimesh", "pyrr", "Pillow", "tqdm")


def egl_devices() -> list[dict]:
    """[{index, extensions, drm}] of the devices ``eglQueryDevicesEXT`` reports; EGLError
    naming the step when libEGL cannot be loaded or cannot enumerate devices."""
    name = ctypes.util.find_library("EGL") or "libEGL.so.1"
    try:
        egl = ctypes.CDLL(name)
    except OSError as exc:
        raise EGLError(f"step 'load libEGL' failed ({exc}). Install Mesa's EGL and its "
                       f"software rasteriser: {APT_FIX}") from None
    egl.eglGetProcAddress.restype = c_void_p
    egl.eglGetProcAddress.argtypes = [c_char_p]
    query = egl.eglGetProcAddress(b"eglQueryDevicesEXT")
    string = egl.eglGetProcAddress(b"eglQueryDeviceStringEXT")
    if not query or not string:
        raise EGLError("step 'enumerate EGL devices' failed: libEGL lacks "
                       "EGL_EXT_device_enumeration (a libglvnd libEGL provides it; "
                       f"{APT_FIX})")
    query = CFUNCTYPE(c_uint, c_int, POINTER(c_void_p), POINTER(c_int))(query)
    string = CFUNCTYPE(c_char_p, c_void_p, c_int)(string)
    count = c_int(0)
    if not query(0, None, byref(count)):
        raise EGLError("step 'enumerate EGL devices' failed: eglQueryDevicesEXT returned "
                       "EGL_FALSE")
    handles = (c_void_p * max(count.value, 1))()
    query(count.value, handles, byref(count))
    out = []
    for i in range(count.value):
        ext = (string(handles[i], EGL_EXTENSIONS) or b"").decode()
        drm = string(handles[i], EGL_DRM_DEVICE_FILE_EXT) if "drm" in ext else None
        out.append({"index": i, "extensions": ext.split(), "drm": drm.decode() if drm else None})
    return out


def gl_info(device: int | None) -> dict:
    """GL vendor, renderer, version and limits of a context on EGL ``device``."""
    with GLContext(device) as gl:
        info = gl.ctx.info
        return {"device": gl.info["device"], "vendor": info["GL_VENDOR"],
                "renderer": info["GL_RENDERER"], "version": info["GL_VERSION"],
                "max_size": min(info["GL_MAX_TEXTURE_SIZE"], *info["GL_MAX_VIEWPORT_DIMS"]),
                "max_samples": info.get("GL_MAX_SAMPLES", 1),
                "clip_control_missing": clip_control_missing(gl.ctx)}


def versions() -> dict[str, str]:
    """{distribution: version or "not installed"} for glshade's dependencies."""
    out = {}
    for dist in DEPENDENCIES:
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[dist] = "not installed"
    return out


def _device_line(d: dict) -> str:
    kind = "software" if "EGL_MESA_device_software" in d["extensions"] else "hardware"
    drm = f", DRM {d['drm']}" if d["drm"] else ""
    return f"  device {d['index']}: {kind}{drm} ({' '.join(d['extensions']) or 'no extensions'})"


def run(args) -> int:
    """The ``info`` command: print the report; exit 2 (message on stderr) if GL cannot start."""
    from glshade.version import __version__

    print(f"glshade {__version__}, Python {sys.version.split()[0]} ({sys.executable})")
    print("dependencies: " + ", ".join(f"{k} {v}" for k, v in versions().items()))
    devices = egl_devices()
    print(f"EGL devices: {len(devices)}")
    for d in devices:
        print(_device_line(d))
    if not devices:
        raise EGLError("EGL sees no devices: no EGL driver is installed or visible (for "
                       f"software rendering: {APT_FIX}; for a GPU: its vendor's EGL library "
                       "and read access to /dev/dri)")
    g = gl_info(args.device)
    chosen = "--device" if args.device is not None else "default"
    print(f"GL ({chosen}, EGL device {g['device']}): {g['vendor']} | {g['renderer']} | "
          f"{g['version']}")
    print(f"  limits: image sides up to {g['max_size']} px (GL), a pixel budget of "
          f"{DEFAULT_MAX_PIXELS:,} px per image (8192x8192; --max-pixels), MSAA up to "
          f"{g['max_samples']} samples")
    missing = g["clip_control_missing"]
    print("  reversed-Z (camera depth = \"reversed\"): " +
          ("available (glClipControl, float32 depth)" if missing is None else
           f"unavailable: {missing}"))
    return 0

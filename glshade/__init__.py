"""glshade: headless OpenGL Gouraud / Phong / flat shading, cross-checked against a float64
NumPy reference that follows GL's own rasterisation rules.

The public names below load on first use, so ``import glshade`` is cheap and never imports
moderngl: the GL backend (and its EGL stack) loads only when a :class:`Renderer` is made, and
``render(scene, backend="reference")`` works where moderngl is missing.
"""
from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from glshade.version import __version__

_LAZY = {
    "Camera": "glshade.model.camera",
    "ClipControlError": "glshade.model.errors",
    "ClosedError": "glshade.model.errors", "EGLError": "glshade.model.errors",
    "GlshadeError": "glshade.model.errors", "SceneError": "glshade.model.errors",
    "ShaderError": "glshade.model.errors", "RenderWarning": "glshade.model.errors",
    "DirectionalLight": "glshade.model.lights", "PointLight": "glshade.model.lights",
    "SpotLight": "glshade.model.lights",
    "Material": "glshade.model.material", "BrdfTable": "glshade.model.brdf_table",
    "AnisotropicBrdfTable": "glshade.model.brdf_aniso",
    "Mesh": "glshade.model.mesh", "MeshWarning": "glshade.model.mesh",
    "Scene": "glshade.model.scene", "preset": "glshade.model.presets",
    "Texture": "glshade.model.texture",
    "cube": "glshade.model.primitives", "icosphere": "glshade.model.primitives",
    "plane": "glshade.model.primitives", "torus": "glshade.model.primitives",
    "uv_sphere": "glshade.model.primitives",
    "load_mesh": "glshade.io.meshfile", "load_meshes": "glshade.io.meshfile",
    "load_scene": "glshade.io.scenefile",
    "VariantKey": "glshade.plan.variant", "variant_key": "glshade.plan.variant",
    "RenderOptions": "glshade.plan.options",
    "Renderer": "glshade.gl.renderer",
    "render_reference": "glshade.reference.renderer",
    "Frame": "glshade.frame", "quantize": "glshade.frame",
    "DiffReport": "glshade.pixeldiff", "assert_close": "glshade.pixeldiff",
    "Tolerance": "glshade.tolerance",
    "advise": "glshade.accuracy.advise",
    "diff": "glshade.pixeldiff", "render": "glshade.oneshot",
    "view": "glshade.view",
}
__all__ = [
    "AnisotropicBrdfTable", "BrdfTable", "Camera", "ClipControlError", "ClosedError",
    "DiffReport", "DirectionalLight", "EGLError", "Frame", "GlshadeError", "Material", "Mesh",
    "MeshWarning", "PointLight", "RenderOptions", "RenderWarning", "Renderer", "Scene",
    "SceneError", "ShaderError", "SpotLight", "Texture", "Tolerance", "VariantKey",
    "__version__", "advise", "assert_close", "cube", "diff", "icosphere", "load_mesh",
    "load_meshes", "load_scene", "plane", "preset", "quantize", "render", "render_reference",
    "torus", "uv_sphere", "variant_key", "view",
]
# the lazily loaded names are exactly the public ones (tests/package/test_typing.py checks it)


def __getattr__(name: str) -> object:
    """Import the module that defines public ``name`` on first access, and cache it here."""
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'glshade' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)


if TYPE_CHECKING:  # for type checkers and IDEs; never executed
    from glshade.accuracy.advise import advise
    from glshade.frame import Frame, quantize
    from glshade.gl.renderer import Renderer
    from glshade.io.meshfile import load_mesh, load_meshes
    from glshade.io.scenefile import load_scene
    from glshade.model.brdf_aniso import AnisotropicBrdfTable
    from glshade.model.brdf_table import BrdfTable
    from glshade.model.camera import Camera
    from glshade.model.errors import (
        ClipControlError,
        ClosedError,
        EGLError,
        GlshadeError,
        RenderWarning,
        SceneError,
        ShaderError,
    )
    from glshade.model.lights import DirectionalLight, PointLight, SpotLight
    from glshade.model.material import Material
    from glshade.model.mesh import Mesh, MeshWarning
    from glshade.model.presets import preset
    from glshade.model.primitives import cube, icosphere, plane, torus, uv_sphere
    from glshade.model.scene import Scene
    from glshade.model.texture import Texture
    from glshade.pixeldiff import DiffReport, assert_close
    from glshade.plan.options import RenderOptions
    from glshade.plan.variant import VariantKey, variant_key
    from glshade.reference.renderer import render_reference
    from glshade.tolerance import Tolerance
    from glshade.view import view

"""GPU copies of material texture maps (:class:`glshade.model.texture.Texture`), one per
texture and context, uploaded once and reused while the texture is alive.

uint8 sRGB maps become SRGB8_ALPHA8 textures (GL decodes each texel to linear before it
filters), uint8 linear maps RGBA8, float maps RGBA32F.  Rows are uploaded bottom-up, so
texture coordinate v = 0 samples the image's bottom row.  Trilinear maps get every mip level
of ``Texture.levels()`` (computed in NumPy, so both backends filter the same levels).
"""
from __future__ import annotations

import numpy as np

from glshade.gl.clip_control import gl_function
from glshade.gl.texture_cache import TextureCache
from glshade.model.texture import Texture

#: texture unit of each map's sampler (BRDF tables use 0, light lists 1)
MAP_UNITS = {"diffuse_map": 2, "specular_map": 3, "emissive_map": 4, "normal_map": 5}
GL_SRGB8_ALPHA8 = 0x8C43
GL_TEXTURE_2D = 0x0DE1
GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T = 0x2802, 0x2803
GL_MIRRORED_REPEAT = 0x8370


def _bottom_up(level: np.ndarray) -> bytes:
    return np.ascontiguousarray(level[::-1]).tobytes()


class MapTextures(TextureCache):
    """moderngl textures of :class:`Texture` objects in one context (freed on the next lookup
    after their Texture is gone); ``get(texture)`` gives one with its wrap mode and filter."""

    def _upload(self, texture: Texture):
        ctx = self._ctx
        levels = texture.levels() if texture.filter == "trilinear" else texture.levels()[:1]
        kwargs: dict = {"dtype": "f1" if texture.eight_bit else "f4"}
        if texture.eight_bit and texture.colorspace == "srgb":
            kwargs["internal_format"] = GL_SRGB8_ALPHA8
        tex = ctx.texture(texture.size, 4, _bottom_up(levels[0]), **kwargs)
        if len(levels) > 1:
            tex.build_mipmaps(0, len(levels) - 1)     # allocates the levels; then ours
            for k, level in enumerate(levels[1:], 1):
                tex.write(_bottom_up(level), level=k)
        linear = ctx.LINEAR_MIPMAP_LINEAR if len(levels) > 1 else ctx.LINEAR
        tex.filter = (ctx.NEAREST, ctx.NEAREST) if texture.filter == "nearest" else \
            (linear, ctx.LINEAR)
        tex.repeat_x = tex.repeat_y = texture.wrap == "repeat"
        if texture.wrap == "mirror":
            tex.use(MAP_UNITS["diffuse_map"])
            set_parameter = gl_function("glTexParameteri")
            set_parameter(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_MIRRORED_REPEAT)
            set_parameter(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_MIRRORED_REPEAT)
        return tex

    def bound(self, material) -> tuple[tuple[int, object], ...]:
        """(unit, moderngl texture) of each map ``material`` has, to bind before its draw."""
        return tuple((MAP_UNITS[name], self.get(t)) for name, t in material.maps.items())

"""The options of one frame, as one validated, hashable record shared by both backends.

:meth:`glshade.Renderer.render`, :func:`glshade.render_reference` and :func:`glshade.render`
take these as keyword arguments (their public face; ``tests/plan/test_options.py`` checks that
their signatures list exactly these fields with these defaults) and turn them into one
:class:`RenderOptions` at once, which then travels unchanged through planning and drawing.
"""
from __future__ import annotations

from dataclasses import dataclass, fields
from functools import cached_property
from typing import Any

from glshade.model import validate as v
from glshade.model.errors import SceneError
from glshade.model.scene import SHADING_CHOICES
from glshade.plan.culling import CULL_MODES, LIGHT_THRESHOLD_LEVELS
from glshade.plan.tiles import LIGHT_LISTS
from glshade.typing import CullMode, ShadingChoice

# the fields that change what is drawn; the rest (depth, dtype, srgb) only change what is read
PLAN_FIELDS = ("shading", "cull", "specialize", "light_threshold", "max_error", "light_lists")


@v.known_arguments
@dataclass(frozen=True)
class RenderOptions:
    """How to draw and read one frame.

    Parameters
    ----------
    shading : {"phong", "gouraud", "flat", "auto", "adaptive"}
        Where lighting runs: per fragment, per vertex, per face; ``"auto"`` picks one per mesh
        within ``max_error`` levels of per-fragment lighting (``frame.choices`` says what and
        why); ``"adaptive"`` picks per triangle from a conservative bound of
        |Gouraud - Phong| (``frame.split``).
    depth : bool
        Also read the depth buffer (a readback; ``frame.depth`` is None otherwise).
    cull : {"auto", "none", "back", "front"}
        ``"auto"``: back faces of closed meshes the camera is outside of.
    specialize : bool
        False draws with the general program (every feature compiled in, lights padded).
    light_threshold : float
        Drop a light for a mesh if it cannot add this many 8-bit levels there.
    max_error : float
        The budget, in 8-bit levels, of ``shading="auto"`` and ``"adaptive"``.
    dtype : {"float32", "uint8"}
        ``"float32"``: linear, unclamped colour (the oracle); ``"uint8"``: clamped and quantised
        levels, equal to ``frame.to_uint8()`` of the float frame.
    srgb : bool
        With ``dtype="uint8"`` only: sRGB-encode on write.
    light_lists : {"auto", "tiled", "all"}
        Whether fragment-lit draws sum only the point / spot lights whose range reaches their
        screen tile (``"auto"``: where that pays).
    """

    shading: ShadingChoice = "phong"
    depth: bool = False
    cull: CullMode = "auto"
    specialize: bool = True
    light_threshold: float = LIGHT_THRESHOLD_LEVELS
    max_error: float = 1.0
    dtype: str = "float32"
    srgb: bool = False
    light_lists: str = "auto"

    def __post_init__(self) -> None:
        v.choice(self.shading, "shading", SHADING_CHOICES)
        v.choice(self.cull, "cull", CULL_MODES)
        v.choice(self.light_lists, "light_lists", LIGHT_LISTS)
        for name in ("depth", "specialize"):
            if not isinstance(getattr(self, name), bool):
                raise SceneError(f"{name}: expected True or False, got {getattr(self, name)!r}")
        v.check_frame_dtype(self.dtype, self.srgb)

    @classmethod
    def of(cls, options: RenderOptions | None = None, **keywords: Any) -> RenderOptions:
        """``options`` with ``keywords`` replacing its fields (a new, validated record); with
        no ``options``, the defaults."""
        if options is None:
            return cls(**keywords)
        if not isinstance(options, RenderOptions):
            raise SceneError(f"options: expected a glshade.RenderOptions, got "
                             f"{type(options).__name__}")
        return cls(**{**options.as_dict(), **keywords})

    def as_dict(self) -> dict[str, Any]:
        """The fields as keyword arguments."""
        return {f.name: getattr(self, f.name) for f in fields(self)}

    @property
    def eight_bit(self) -> bool:
        """True for a uint8 frame."""
        return self.dtype == "uint8"

    @cached_property
    def plan_key(self) -> tuple[Any, ...]:
        """What a cached draw plan depends on: the fields that change what is drawn."""
        return tuple(getattr(self, name) for name in PLAN_FIELDS)

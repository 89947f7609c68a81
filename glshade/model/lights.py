"""Point, directional and spot lights: frozen, validated dataclasses (pure data, no GL).

Positions and directions are world-space float64; intensities linear RGB.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TypeAlias

from glshade.model import validate as v
from glshade.model.converted import Converted
from glshade.model.errors import SceneError
from glshade.model.reprs import num, vec
from glshade.typing import ColorLike, Vec3, Vec3Like


def _range(value: float | None, field: str) -> float | None:
    """None (no range: today's unbounded falloff) or a finite distance > 0 in world units."""
    if value is None:
        return None
    return v.finite_float(value, field, minimum=0.0, strict_min=True)


def _attenuation(value: Vec3Like, field: str) -> Vec3:
    att = v.vec3(value, field, nonnegative=True)
    if not any(att):
        raise SceneError(f"{field}: all three terms are 0; use (1, 0, 0) for no falloff "
                         "or (0, 0, 1) for inverse-square")
    return att


def _unit_direction(value: Vec3Like, name: str) -> Vec3:
    d = v.vec3(value, name, nonzero=True)
    scale = max(abs(x) for x in d)
    x, y, z = (c / scale for c in d)
    n = math.sqrt(x * x + y * y + z * z)
    if not (n > 0 and math.isfinite(n)):
        raise SceneError(f"{name}: cannot be normalised, got {(x, y, z)}")
    return x / n, y / n, z / n


@v.known_arguments
@dataclass(frozen=True, repr=False)
class PointLight:
    """Point light at ``position`` (world), ``att = 1/(a + b*d + c*d^2)``, d in world units.

    Parameters
    ----------
    position : (3,) float
        World position.
    intensity : (3,) float or float
        Linear RGB intensity Il, >= 0 (a scalar is grey).
    attenuation : (3,) float
        (a, b, c) of ``att = 1/(a + b*d + c*d^2)``, >= 0, not all 0 ((1, 0, 0): no falloff;
        (0, 0, 1): inverse-square).
    range : float or None
        None (default: the falloff never reaches 0) or r > 0 in world units: the falloff is
        multiplied by the window ``max(1 - (d/r)^4, 0)^2`` (three.js, Filament, Godot), exactly 0
        from d = r on, so the light costs nothing where it cannot reach.

    Raises
    ------
    SceneError
        A field out of range (the message names it).
    """

    position: Converted[Vec3Like, Vec3] = Converted((0.0, 0.0, 5.0), v.point)
    intensity: Converted[ColorLike, Vec3] = Converted((1.0, 1.0, 1.0), v.color)
    attenuation: Converted[Vec3Like, Vec3] = Converted((1.0, 0.0, 0.0), _attenuation)
    range: Converted[float | None, float | None] = Converted(None, _range)

    def __repr__(self) -> str:
        return (f"PointLight(position {vec(self.position)}, intensity {vec(self.intensity)}, "
                f"attenuation {vec(self.attenuation)})")


@v.known_arguments
@dataclass(frozen=True, repr=False)
class DirectionalLight:
    """Light from infinity; ``direction`` is the way the light travels (L = -direction).

    Parameters
    ----------
    direction : (3,) float
        World direction the light travels, nonzero (stored unit length).
    intensity : (3,) float or float
        Linear RGB intensity Il, >= 0 (a scalar is grey).

    Raises
    ------
    SceneError
        A field out of range (the message names it).
    """

    direction: Converted[Vec3Like, Vec3] = Converted((0.0, 0.0, -1.0), _unit_direction)
    intensity: Converted[ColorLike, Vec3] = Converted((1.0, 1.0, 1.0), v.color)

    def __repr__(self) -> str:
        return (f"DirectionalLight(direction {vec(self.direction)}, intensity "
                f"{vec(self.intensity)})")


@v.known_arguments
@dataclass(frozen=True, repr=False)
class SpotLight:
    """Point light limited to a cone (OpenGL 1.x).

    ``spot = max(-L.D, 0)^exponent`` inside ``-L.D >= cos(cutoff)``, else 0.

    Parameters
    ----------
    position : (3,) float
        World position.
    direction : (3,) float
        World direction D of the cone's axis, nonzero (stored unit length).
    intensity : (3,) float or float
        Linear RGB intensity Il, >= 0 (a scalar is grey).
    attenuation : (3,) float
        (a, b, c) of ``att = 1/(a + b*d + c*d^2)``, as for :class:`PointLight`.
    cutoff : float
        Half-angle of the cone in degrees, 0..90.
    exponent : float
        Spot exponent, >= 0.
    range : float or None
        As for :class:`PointLight` (None: unbounded).

    Attributes
    ----------
    cos_cutoff : float
        ``cos(cutoff)``.

    Raises
    ------
    SceneError
        A field out of range (the message names it).
    """

    position: Converted[Vec3Like, Vec3] = Converted((0.0, 0.0, 5.0), v.point)
    direction: Converted[Vec3Like, Vec3] = Converted((0.0, 0.0, -1.0), _unit_direction)
    intensity: Converted[ColorLike, Vec3] = Converted((1.0, 1.0, 1.0), v.color)
    attenuation: Converted[Vec3Like, Vec3] = Converted((1.0, 0.0, 0.0), _attenuation)
    cutoff: Converted[float, float] = Converted(25.0, v.bounded(minimum=0.0, maximum=90.0))
    exponent: Converted[float, float] = Converted(8.0, v.bounded(minimum=0.0))
    range: Converted[float | None, float | None] = Converted(None, _range)

    def __repr__(self) -> str:
        return (f"SpotLight(position {vec(self.position)}, direction {vec(self.direction)}, "
                f"cutoff {num(self.cutoff)}°, exponent {num(self.exponent)}, intensity "
                f"{vec(self.intensity)}, attenuation {vec(self.attenuation)})")

    @property
    def cos_cutoff(self) -> float:
        return math.cos(math.radians(self.cutoff))


Light: TypeAlias = PointLight | DirectionalLight | SpotLight

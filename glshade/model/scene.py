"""The scene: meshes, lights and a camera, as one frozen, validated dataclass (pure data, no GL).

Field paths in error messages are relative to the object (``attenuation: ...``); a
:class:`Scene` prefixes them (``lights[2].attenuation: ...``).
"""
from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from typing import Any, TypeVar, cast

from glshade.model import validate as v
from glshade.model.brdf_aniso import AnisotropicBrdfTable
from glshade.model.camera import Camera
from glshade.model.converted import Converted
from glshade.model.errors import SceneError
from glshade.model.lights import DirectionalLight, Light, PointLight, SpotLight
from glshade.model.material import SPECULAR_MODELS
from glshade.model.mesh import Mesh
from glshade.model.reprs import vec
from glshade.typing import ColorLike, Shading, ShadingChoice, SpecularModel, Vec3

SHADINGS: tuple[Shading, ...] = ("flat", "gouraud", "phong")   # where one draw runs shade()
# what a render may ask for: a shading, or "auto" (one per mesh) / "adaptive" (per triangle)
SHADING_CHOICES: tuple[ShadingChoice, ...] = SHADINGS + ("auto", "adaptive")


_L = TypeVar("_L", PointLight, DirectionalLight, SpotLight)
LIGHT_TYPES = (PointLight, DirectionalLight, SpotLight)


def _as_tuple(value: object, single: type | tuple[type, ...], name: str) -> tuple[Any, ...]:
    """A tuple from a sequence, or from one object of type ``single`` (the items are checked
    by the caller)."""
    if isinstance(value, single):
        return (value,)
    if isinstance(value, (str, bytes)) or value is None:
        raise SceneError(f"{name}: expected a list, got {value!r}")
    try:
        return tuple(cast(Iterable[Any], value))     # TypeError if it is not iterable
    except TypeError:
        raise SceneError(f"{name}: expected a list, got {type(value).__name__}") from None


def _meshes(value: Mesh | Iterable[Mesh], field: str) -> tuple[Mesh, ...]:
    meshes = _as_tuple(value, Mesh, field)
    for i, m in enumerate(meshes):
        if not isinstance(m, Mesh):
            raise SceneError(f"{field}[{i}]: expected a glshade.Mesh, got {type(m).__name__}")
        if isinstance(m.material.brdf, AnisotropicBrdfTable) and m.tangents is None:
            raise SceneError(f"{field}[{i}].tangents: {m.name!r} has an anisotropic BRDF, "
                             "which needs per-vertex tangents; pass Mesh(tangents=(N, 3) "
                             "array) or use mesh.with_tangents(axis=(1, 0, 0))")
        if m.material.maps and m.uvs is None:
            raise SceneError(f"{field}[{i}].uvs: {m.name!r} has a material with "
                             f"{', '.join(m.material.maps)}, which needs texture coordinates; "
                             "pass Mesh(uvs=(N, 2) array), use a primitive that has them "
                             "(plane, cube, uv_sphere, torus; icosphere has none), load a "
                             "file that has them, or drop the maps")
    return meshes


def _lights(value: Light | Iterable[Light], field: str) -> tuple[Light, ...]:
    lights: tuple[Light, ...] = _as_tuple(value, LIGHT_TYPES, field)
    for i, light in enumerate(lights):
        if not isinstance(light, LIGHT_TYPES):
            raise SceneError(f"{field}[{i}]: expected PointLight, DirectionalLight or "
                             f"SpotLight, got {type(light).__name__}")
    return lights


@v.known_arguments
@dataclass(frozen=True, repr=False)
class Scene:
    """Meshes, lights and a camera.

    Parameters
    ----------
    meshes : sequence of Mesh
        What is drawn (stored as a tuple).
    lights : sequence of PointLight, DirectionalLight or SpotLight
        The lights, in order (stored as a tuple).
    camera : Camera or None
        None (the default) frames the meshes exactly as a scene file without a camera does:
        ``Camera.fit(meshes, aspect=width / height)`` at the size it is rendered at
        (:meth:`framed`); ``camera_fitted`` then says so.  Without meshes: ``Camera()``.
    ambient : (3,) float or float
        Scene ambient intensity Ia, linear RGB, >= 0 (a scalar is grey).
    background : (3,) float or float
        Linear RGB of uncovered pixels, >= 0.
    specular_model : {"phong", "blinn", "cook-torrance"}
        "phong" (R.V), "blinn" (N.H) or "cook-torrance" (Beckmann, Fresnel, G; the materials'
        roughness, ior and fresnel).
    two_sided : bool
        Light back faces with the normal flipped toward the viewer.

    Attributes
    ----------
    camera_fitted : bool
        True when ``camera`` was None and the camera is fitted to the meshes.

    Raises
    ------
    SceneError
        A field of the wrong kind or out of range, e.g. ``meshes[i].tangents`` for a mesh with
        an anisotropic BRDF and no tangents (the message names the field).
    """

    meshes: Converted[Mesh | Iterable[Mesh], tuple[Mesh, ...]] = Converted((), _meshes)
    lights: Converted[Light | Iterable[Light], tuple[Light, ...]] = Converted((), _lights)
    camera: Camera = None  # type: ignore[assignment]  # None: fitted in __post_init__
    ambient: Converted[ColorLike, Vec3] = Converted((0.2, 0.2, 0.2), v.color)
    background: Converted[ColorLike, Vec3] = Converted((0.0, 0.0, 0.0), v.color)
    specular_model: SpecularModel = "phong"
    two_sided: bool = False
    camera_fitted: bool = field(default=False, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.camera is None:   # derived from the meshes: set once, as __init__ sets fields
            object.__setattr__(self, "camera", Camera.fit(self.meshes) if self.meshes
                               else Camera())
            object.__setattr__(self, "camera_fitted", bool(self.meshes))
        if not isinstance(self.camera, Camera):
            raise SceneError(f"camera: expected a glshade.Camera, got "
                             f"{type(self.camera).__name__}")
        v.choice(self.specular_model, "specular_model", SPECULAR_MODELS)
        if not isinstance(self.two_sided, bool):
            raise SceneError(f"two_sided: expected True or False, got {self.two_sided!r}")

    def __repr__(self) -> str:
        kinds: dict[str, int] = {}
        for light in self.lights:
            name = type(light).__name__.removesuffix("Light").lower()
            kinds[name] = kinds.get(name, 0) + 1
        lights = ", ".join(f"{n} {k}" for k, n in kinds.items()) or "no lights"
        meshes = ", ".join(f"{m.name} ({m.triangle_count:,} faces)" for m in self.meshes[:4])
        more = f", ... {len(self.meshes) - 4} more" if len(self.meshes) > 4 else ""
        return (f"Scene({len(self.meshes)} meshes: {meshes}{more}; {lights}; "
                f"{self.specular_model}{', two-sided' if self.two_sided else ''}, ambient "
                f"{vec(self.ambient)}\n      {self.camera!r})")

    def replace(self, **changes: Any) -> Scene:
        """A copy with some fields changed (validated again); a fitted camera is fitted again
        to the new meshes unless ``camera`` is among the changes."""
        if self.camera_fitted and "camera" not in changes:
            changes["camera"] = None
        return replace(self, **changes)

    def framed(self, size: Any) -> Scene:
        """This scene as a render of ``size`` (width, height) sees it: with a fitted camera
        (``camera_fitted``), the camera that frames the meshes at that aspect ratio, as a scene
        file's fitted camera does; otherwise the scene itself."""
        if not self.camera_fitted:
            return self
        width, height = v.check_size(size)
        if width == height:
            return self
        fitted = replace(self, camera=Camera.fit(self.meshes, aspect=width / height))
        object.__setattr__(fitted, "camera_fitted", True)   # derived state, set once
        return fitted

    def lights_of(self, kind: type[_L]) -> tuple[_L, ...]:
        """The lights of one type, in scene order."""
        return tuple(light for light in self.lights if type(light) is kind)

"""The look-at camera (OpenGL conventions) and camera moves such as :func:`orbit`."""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from glshade.model import validate as v
from glshade.model.errors import SceneError
from glshade.model.material import Vec3

PROJECTIONS = ("perspective", "orthographic")


@dataclass(frozen=True)
class Camera:
    """Look-at camera, OpenGL conventions (right-handed, looks down -Z of eye space).

    fov_y: full vertical field of view in degrees (perspective).
    height: full view height in world units (orthographic).
    near, far: clip distances along the view axis, 0 < near < far.
    """

    eye: Vec3 = (0.0, 0.0, 3.0)
    target: Vec3 = (0.0, 0.0, 0.0)
    up: Vec3 = (0.0, 1.0, 0.0)
    fov_y: float = 45.0
    near: float = 0.1
    far: float = 100.0
    projection: str = "perspective"
    height: float = 2.0

    def __post_init__(self):
        for name in ("eye", "target", "up"):
            object.__setattr__(self, name, v.vec3(getattr(self, name), f"camera.{name}"))
        fwd = [t - e for t, e in zip(self.target, self.eye)]
        if not any(fwd):
            raise SceneError("camera.target: equals camera.eye; the camera needs a direction")
        cross = (fwd[1] * self.up[2] - fwd[2] * self.up[1],
                 fwd[2] * self.up[0] - fwd[0] * self.up[2],
                 fwd[0] * self.up[1] - fwd[1] * self.up[0])
        size = math.sqrt(sum(x * x for x in fwd)) * math.sqrt(sum(x * x for x in self.up))
        if size == 0 or math.sqrt(sum(x * x for x in cross)) <= 1e-9 * size:
            raise SceneError("camera.up: is zero or parallel to the view direction; "
                             "choose an up vector that is not along target - eye")
        v.choice(self.projection, "camera.projection", PROJECTIONS)
        object.__setattr__(self, "fov_y", v.finite_float(self.fov_y, "camera.fov_y",
                                                         minimum=0.0, strict_min=True,
                                                         maximum=179.0))
        object.__setattr__(self, "near", v.finite_float(self.near, "camera.near",
                                                        minimum=0.0, strict_min=True))
        object.__setattr__(self, "far", v.finite_float(self.far, "camera.far"))
        if not self.far > self.near:
            raise SceneError(f"camera.far: must be > near ({self.near:g}), got {self.far:g}")
        object.__setattr__(self, "height", v.finite_float(self.height, "camera.height",
                                                          minimum=0.0, strict_min=True))


def orbit(camera: Camera, degrees: float) -> Camera:
    """``camera`` with its eye turned by ``degrees`` about the axis through its target along
    its up vector (right-handed: positive turns counter-clockwise seen from above)."""
    axis = np.asarray(camera.up, float) / np.linalg.norm(camera.up)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    a = math.radians(degrees)
    rot = np.eye(3) + math.sin(a) * k + (1 - math.cos(a)) * (k @ k)
    target = np.asarray(camera.target, float)
    eye = target + rot @ (np.asarray(camera.eye, float) - target)
    return replace(camera, eye=tuple(float(x) for x in eye))

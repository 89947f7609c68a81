"""The look-at camera (OpenGL conventions) and camera moves such as :func:`orbit`."""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, cast

import numpy as np

from glshade.model import validate as v
from glshade.model.converted import Converted
from glshade.model.errors import SceneError
from glshade.model.reprs import num, vec
from glshade.typing import DepthMode, Float64Array, Projection, Vec3, Vec3Like

if TYPE_CHECKING:
    from glshade.model.mesh import Mesh

PROJECTIONS: tuple[Projection, ...] = ("perspective", "orthographic")
DEPTH_MODES: tuple[DepthMode, ...] = ("standard", "reversed")
#: the smallest fov_y (degrees) and near / orthographic height (world units) accepted: below
#: them the projection's float arithmetic underflows (a fov_y or near of 5e-324, found by the
#: scene fuzzer, made a NaN projection and an empty image) or GL's float32 one overflows
MIN_FOV_Y = 1e-6
MIN_EXTENT = 1e-30


@v.known_arguments
@dataclass(frozen=True, repr=False)
class Camera:
    """Look-at camera, OpenGL conventions (right-handed, looks down -Z of eye space).

    Parameters
    ----------
    eye : (3,) float
        Camera position, world units.
    target : (3,) float
        The point looked at, world units; must differ from ``eye``.
    up : (3,) float
        Up direction, world; nonzero and not parallel to ``target - eye``.
    fov_y : float
        Full vertical field of view in degrees, 1e-6 <= fov_y <= 179 (perspective).
    near, far : float
        Clip distances along the view axis in world units, 1e-30 <= near < far.
    projection : {"perspective", "orthographic"}
        The projection.
    height : float
        Full view height in world units, >= 1e-30 (orthographic).
    depth : {"standard", "reversed"}
        ``"standard"``: 24-bit depth, window depth 0 at near, ``less`` test.  ``"reversed"``
        (reversed-Z): float32 depth, glClipControl ZERO_TO_ONE, window depth 1 at near and 0 at
        far, ``greater`` test, which resolves about 1e-7 of the distance at every distance; see
        :func:`glshade.plan.transforms.depth_step`.

    Raises
    ------
    SceneError
        A field out of range (the message names ``camera.<field>``).
    """

    eye: Converted[Vec3Like, Vec3] = Converted((0.0, 0.0, 3.0), v.point, path="camera.eye")
    target: Converted[Vec3Like, Vec3] = Converted((0.0, 0.0, 0.0), v.point,
                                                  path="camera.target")
    up: Converted[Vec3Like, Vec3] = Converted((0.0, 1.0, 0.0), v.point, path="camera.up")
    fov_y: Converted[float, float] = Converted(
        45.0, v.bounded(minimum=MIN_FOV_Y, maximum=179.0), path="camera.fov_y")
    near: Converted[float, float] = Converted(
        0.1, v.bounded(minimum=MIN_EXTENT), path="camera.near")
    far: Converted[float, float] = Converted(100.0, v.bounded(), path="camera.far")
    projection: Converted[Projection, Projection] = Converted(
        "perspective", v.one_of(PROJECTIONS), path="camera.projection")
    height: Converted[float, float] = Converted(
        2.0, v.bounded(minimum=MIN_EXTENT), path="camera.height")
    depth: Converted[DepthMode, DepthMode] = Converted(
        "standard", v.one_of(DEPTH_MODES), path="camera.depth")

    def __post_init__(self) -> None:
        fwd = [t - e for t, e in zip(self.target, self.eye, strict=True)]
        if not any(fwd):
            raise SceneError("camera.target: equals camera.eye; the camera needs a direction")
        cross = (fwd[1] * self.up[2] - fwd[2] * self.up[1],
                 fwd[2] * self.up[0] - fwd[0] * self.up[2],
                 fwd[0] * self.up[1] - fwd[1] * self.up[0])
        size = math.sqrt(sum(x * x for x in fwd)) * math.sqrt(sum(x * x for x in self.up))
        if size == 0 or math.sqrt(sum(x * x for x in cross)) <= 1e-9 * size:
            raise SceneError("camera.up: is zero or parallel to the view direction; "
                             "choose an up vector that is not along target - eye")
        if not self.far > self.near:
            raise SceneError(f"camera.far: must be > near ({self.near:g}), got {self.far:g}")

    def __repr__(self) -> str:
        lens = f"fov_y {num(self.fov_y)}°" if self.projection == "perspective" else \
            f"height {num(self.height)}"
        return (f"Camera({self.projection}, {lens}, eye {vec(self.eye)} -> target "
                f"{vec(self.target)}, up {vec(self.up)}, near {num(self.near)}, far "
                f"{num(self.far)}{', reversed-Z' if self.depth == 'reversed' else ''})")

    @classmethod
    def fit(cls, meshes: Mesh | Sequence[Mesh], direction: Vec3Like = (0.0, 0.0, -1.0),
            fov_y: float = 45.0, margin: float = 0.1, *,
            projection: Projection = "perspective", up: Vec3Like = (0.0, 1.0, 0.0),
            aspect: float = 1.0, depth: DepthMode = "standard") -> Camera:
        """A camera looking along ``direction`` (world, eye -> target) that frames every mesh.

        The world bounding boxes of ``meshes`` (a Mesh or a sequence) fit inside the view with
        ``margin`` (a fraction of the half-width) to spare on the tighter side; ``aspect`` is
        the image width / height. Works at any scale and distance from the origin: near and
        far hug the boxes. Orthographic cameras get the ``height`` that frames them.
        ``depth``: the camera's depth mode ("standard" or "reversed").
        """
        corners = world_corners(meshes)
        fwd = v.vec3(direction, "direction")
        if not any(fwd):
            raise SceneError("direction: must not be zero")
        v.choice(projection, "projection", PROJECTIONS)
        fov_y = v.finite_float(fov_y, "fov_y", minimum=MIN_FOV_Y, maximum=179.0)
        margin = v.finite_float(margin, "margin", minimum=0.0, maximum=10.0)
        aspect = v.finite_float(aspect, "aspect", minimum=0.0, strict_min=True)
        v.choice(depth, "depth", DEPTH_MODES)
        basis = _view_basis(np.asarray(fwd, float), np.asarray(v.vec3(up, "up"), float))
        target = 0.5 * (corners.min(axis=0) + corners.max(axis=0))
        x, y, z = ((corners - target) @ basis.T).T         # right, up, along the view
        radius = max(float(np.linalg.norm(corners - target, axis=1).max()), 1e-300)
        tan_y = math.tan(math.radians(fov_y) / 2) / (1 + margin)
        if projection == "perspective":
            dist = max(float(np.max(np.maximum(np.abs(x) / (tan_y * aspect), np.abs(y) / tan_y)
                                    - z)), float(np.max(-z)) + 1e-3 * radius)
            height = 2.0
        else:
            dist = 2 * radius
            height = 2 * (1 + margin) * max(float(np.max(np.abs(y))),
                                            float(np.max(np.abs(x))) / aspect, 1e-3 * radius)
        along = dist + z                                   # > 0 for every corner
        far = 1.01 * float(along.max()) + 1e-6 * radius
        near = max(0.99 * float(along.min()), 1e-6 * far)
        eye = target - dist * basis[2]
        return cls(eye=eye, target=target, up=basis[1], fov_y=fov_y,
                   near=near, far=far, projection=projection, height=height, depth=depth)


def world_corners(meshes: Mesh | Sequence[Mesh]) -> Float64Array:
    """(8 * len(meshes), 3) world-space corners of each mesh's transformed bounding box."""
    if hasattr(meshes, "local_corners"):
        items = [cast("Mesh", meshes)]
    else:
        items = list(meshes)
    if not items:
        raise SceneError("meshes: nothing to frame (no meshes)")
    out = []
    for m in items:
        local = m.local_corners + m.origin
        matrix = m.model_matrix
        assert matrix is not None  # Mesh fills it in (the identity by default)
        out.append(local @ matrix[:3, :3].T + matrix[:3, 3])
    return np.concatenate(out)


def _view_basis(fwd: np.ndarray, up: np.ndarray) -> np.ndarray:
    """(3, 3) rows: right, up, forward (unit); ``up`` replaced if parallel to ``fwd``."""
    f = fwd / np.linalg.norm(fwd)
    for candidate in (up, np.array([0.0, 0.0, -1.0]), np.array([1.0, 0.0, 0.0])):
        right = np.cross(f, candidate)
        if np.linalg.norm(right) > 1e-6 * np.linalg.norm(candidate):
            right /= np.linalg.norm(right)
            return np.stack([right, np.cross(right, f), f])
    raise SceneError("up: is zero")


def orbit(camera: Camera, degrees: float) -> Camera:
    """``camera`` with its eye turned by ``degrees`` about the axis through its target along
    its up vector (right-handed: positive turns counter-clockwise seen from above)."""
    axis = np.asarray(camera.up, float) / np.linalg.norm(camera.up)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    a = math.radians(degrees)
    rot = np.eye(3) + math.sin(a) * k + (1 - math.cos(a)) * (k @ k)
    target = np.asarray(camera.target, float)
    eye = target + rot @ (np.asarray(camera.eye, float) - target)
    return replace(camera, eye=eye)

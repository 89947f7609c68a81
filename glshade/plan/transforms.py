"""Camera and model matrices, built in float64 with pyrr (column-vector convention: M @ v).

Camera-relative precision (docs/design.md, Conventions): the eye position is subtracted in float64
before anything becomes float32.  Every matrix here maps *mesh-local* coordinates (positions
minus the mesh origin) so the values reaching the GPU are small wherever the scene sits.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pyrr

from glshade.model.camera import Camera

# glshade draws upside down: clip y is negated (and front faces are clockwise in the
# framebuffer), so GL's bottom-up rows read back as row 0 = top with no copy.  Both backends
# apply this to clip coordinates, in exactly one place each (programs.uniform_values and
# reference.clip_coordinates); every other matrix here is the ordinary OpenGL one.
FRAMEBUFFER_FLIP = np.diag([1.0, -1.0, 1.0, 1.0])


def translation(offset) -> np.ndarray:
    """(4, 4) float64 translation by ``offset`` (3,)."""
    m = np.eye(4)
    m[:3, 3] = offset
    return m


def view_rotation(camera: Camera) -> np.ndarray:
    """(4, 4) eye-relative world -> eye space: the look-at rotation with the eye at the origin."""
    eye = np.asarray(camera.eye, dtype=np.float64)
    forward = np.asarray(camera.target, dtype=np.float64) - eye
    m = pyrr.matrix44.create_look_at(np.zeros(3), forward, np.asarray(camera.up, np.float64),
                                     dtype=np.float64)
    return np.ascontiguousarray(m.T)


def projection_matrix(camera: Camera, aspect: float) -> np.ndarray:
    """(4, 4) eye -> clip; ``aspect`` = width / height.  Standard depth: OpenGL's matrix, clip
    volume -w <= z <= w (near -> NDC z -1, far -> +1).  ``camera.depth == "reversed"``: the
    same x, y rows with z remapped for glClipControl ZERO_TO_ONE, clip volume 0 <= z <= w and
    near -> NDC z 1, far -> 0 (float32 depth then keeps ~1e-7 relative precision throughout)."""
    if camera.projection == "perspective":
        m = pyrr.matrix44.create_perspective_projection(camera.fov_y, aspect, camera.near,
                                                        camera.far, dtype=np.float64)
    else:
        half_h = camera.height / 2.0
        half_w = half_h * aspect
        m = pyrr.matrix44.create_orthogonal_projection(-half_w, half_w, -half_h, half_h,
                                                       camera.near, camera.far,
                                                       dtype=np.float64)
    m = np.ascontiguousarray(m.T)
    if camera.depth == "reversed":
        m[2] = _reversed_z_row(camera)
    return m


def ndc_near_far(camera: Camera) -> tuple[float, float]:
    """NDC z of the near and the far plane: (-1, 1) standard, (1, 0) reversed-Z."""
    return (1.0, 0.0) if camera.depth == "reversed" else (-1.0, 1.0)


def _reversed_z_row(camera: Camera) -> np.ndarray:
    """(4,) the clip-z row of the reversed projection.  Perspective (w = d = -z_eye):
    z_ndc = n (f - d) / ((f - n) d); orthographic (w = 1): z_ndc = (f - d) / (f - n)."""
    n, f = camera.near, camera.far
    if camera.projection == "perspective":
        return np.array([0.0, 0.0, n / (f - n), n * f / (f - n)])
    return np.array([0.0, 0.0, 1.0 / (f - n), f / (f - n)])


@dataclass(frozen=True)
class MeshTransform:
    """Per-draw matrices, float64.

    mvp: (4, 4) mesh-local -> clip.  model_rel: (4, 4) mesh-local -> eye-relative world.
    normal_matrix: (3, 3) inverse transpose of the model matrix's linear part, divided by
    its largest absolute entry (normals are renormalised after it, so only its direction
    matters, and a scale of 1e-200 no longer overflows float32 to inf).
    """

    mvp: np.ndarray
    model_rel: np.ndarray
    normal_matrix: np.ndarray


def mesh_transform(mesh, camera: Camera, aspect: float) -> MeshTransform:
    """Compose ``T(-eye) @ model @ T(origin)`` and the projection, all in float64."""
    eye = np.asarray(camera.eye, dtype=np.float64)
    model_rel = translation(-eye) @ mesh.model_matrix @ translation(mesh.origin)
    mvp = projection_matrix(camera, aspect) @ view_rotation(camera) @ model_rel
    normal = np.linalg.inv(mesh.model_matrix[:3, :3]).T
    return MeshTransform(mvp, model_rel, normal / np.abs(normal).max())


def view_depth_from_window(z_window: np.ndarray, camera: Camera) -> np.ndarray:
    """Eye-space distance along the view axis (world units) from GL window depth in [0, 1]
    (standard: NDC z = 2 z_window - 1; reversed-Z with ZERO_TO_ONE: NDC z = z_window)."""
    n, f = camera.near, camera.far
    z = np.array(z_window, dtype=np.float64)   # one float64 buffer, updated in place
    if camera.depth == "reversed":
        z *= f - n
        if camera.projection == "perspective":   # d = n f / (z (f - n) + n)
            z += n
            return np.divide(n * f, z, out=z)
        return np.subtract(f, z, out=z)          # d = f - z (f - n)
    z *= 2.0
    z -= 1.0                                   # NDC z
    z *= f - n
    if camera.projection == "perspective":
        np.subtract(f + n, z, out=z)
        return np.divide(2.0 * f * n, z, out=z)
    z += f + n
    z *= 0.5
    return z


DEPTH_BITS = 24   # standard depth: a 24-bit unsigned normalised depth buffer (reversed: float32)


def window_depth(camera: Camera, z) -> np.ndarray:
    """Window depth in [0, 1] (float64) of eye distance(s) ``z`` along the view axis."""
    n, f = camera.near, camera.far
    z = np.asarray(z, dtype=np.float64)
    if camera.projection == "perspective":
        ndc = n * (f - z) / ((f - n) * z) if camera.depth == "reversed" else \
            (f + n - 2.0 * f * n / z) / (f - n)
    else:
        ndc = (f - z) / (f - n) if camera.depth == "reversed" else (2.0 * z - f - n) / (f - n)
    return ndc if camera.depth == "reversed" else 0.5 * ndc + 0.5


def depth_step(camera: Camera, z: float) -> float:
    """Smallest separation in world units (along the view axis) that the camera's depth
    buffer resolves at eye distance ``z``: one stored depth unit divided by d(z_window)/dz.

    Standard: the unit is 1 / (2^24 - 1) (24-bit depth), so the step grows as z^2 / near.
    Reversed-Z: the unit is one float32 ulp of the window depth at z, so the step is at most
    about 1.2e-7 z at every distance (less near far; the float32 vertex transform adds a few
    ulps of noise, about 1e-7 z, on top)."""
    n, f = camera.near, camera.far
    if camera.depth == "reversed":
        unit = float(np.spacing(np.float32(window_depth(camera, z))))
    else:
        unit = 1.0 / ((1 << DEPTH_BITS) - 1)
    if camera.projection == "perspective":   # |d z_window / dz| = n f / ((f - n) z^2), both
        return unit * z * z * (f - n) / (f * n)
    return unit * (f - n)                      # |d z_window / dz| = 1 / (f - n), both

"""PyTorch3D's "simple sphere" test scenes (``conformance/pytorch3d/SCENE.md``) in glshade.

Built with glshade's public API only.  Scene A (2020, ``test_simple_sphere_{light,dark}_*``):
ico-sphere level 5, camera distance 2.7 (or elevation = azimuth = 45 deg), light at
(0, 0, +-2).  Scene B (2022, ``..._batched_*_{0,1,2}``): level 3, distance 2 / 4 / 6.  Ambient
0.5 (``Scene.ambient`` 0.5 x ``Material.ambient`` 1), diffuse 0.3, specular 0.2, shininess 64,
no attenuation, vertex colours 1.

The mesh follows SCENE.md 3, not :func:`glshade.icosphere`: trimesh starts from the exact
icosahedron (SCENE.md from the roundings 0.5257 / 0.8507: vertices move by up to 5e-5), orders
faces differently, and glshade.icosphere carries radial, not area-weighted, normals.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from glshade.frame import Frame
from glshade.model.camera import Camera
from glshade.model.lights import PointLight
from glshade.model.material import Material
from glshade.model.mesh import Mesh, area_weighted_normals
from glshade.model.scene import Scene
from glshade.oneshot import render
from glshade.typing import Projection

SIZE = (512, 512)
_NAME = re.compile(r"test_simple_sphere_(?:(?P<batched>batched)_(?P<bshader>flat|gouraud|phong)"
                   r"_FoVPerspectiveCameras_(?P<index>[012])|(?P<light>light|dark)"
                   r"(?:_(?P<shader>flat|gouraud|phong))?_(?P<elevated>elevated_)?"
                   r"(?P<camera>FoVPerspective|FoVOrthographic|Perspective|Orthographic)"
                   r"Cameras)\.png$")


@dataclass(frozen=True)
class Case:
    """One reference image and the scene that made it.

    scene: "A" or "B".  level: ico-sphere subdivision level.  distance: camera distance
    (world units); elevation, azimuth: degrees.  camera: PyTorch3D camera class name less
    "Cameras".  light_z: world z of the point light.  interpolation: how the PNG's renderer
    interpolated ("affine" or "perspective"; glshade is always perspective-correct).
    """

    file: str
    scene: str
    shading: str
    camera: str
    level: int
    distance: float
    elevation: float
    azimuth: float
    light_z: float
    interpolation: str

    @property
    def orthographic(self) -> bool:
        return "Orthographic" in self.camera

    @property
    def render_key(self) -> tuple:
        """Cases with equal keys render the same image (Orthographic == FoVOrthographic)."""
        cam = "ortho" if self.orthographic else self.camera
        return (self.level, self.shading, cam, self.distance, self.elevation, self.light_z)


def parse_case(file: str) -> Case:
    """The :class:`Case` of a reference PNG file name (SCENE.md section 1 naming)."""
    m = _NAME.match(Path(file).name)
    if m is None:
        raise ValueError(f"{file}: not a PyTorch3D simple-sphere reference image name")
    if m["batched"]:
        return Case(Path(file).name, "B", m["bshader"], "FoVPerspective", 3,
                    (2.0, 4.0, 6.0)[int(m["index"])], 0.0, 0.0, 2.0, "perspective")
    up = 45.0 if m["elevated"] else 0.0
    return Case(Path(file).name, "A", m["shader"] or "phong", m["camera"], 5, 2.7, up, up,
                2.0 if m["light"] == "light" else -2.0, "affine")


def ico_sphere(level: int) -> tuple[np.ndarray, np.ndarray]:
    """SCENE.md 3.1-3.2: (V, 3) float64 unit positions (level 0: as tabulated) and (F, 3)
    int64 counter-clockwise faces, V = 10 4^L + 2, F = 20 4^L, in the described order."""
    a, b = 0.5257, 0.8507
    verts = np.array([(-a, b, 0), (a, b, 0), (-a, -b, 0), (a, -b, 0), (0, -a, b), (0, a, b),
                      (0, -a, -b), (0, a, -b), (b, 0, -a), (b, 0, a), (-b, 0, -a), (-b, 0, a)],
                     dtype=np.float64)
    faces = np.array([(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9),
                      (5, 11, 4), (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2),
                      (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
                      (8, 6, 7), (9, 8, 1)], dtype=np.int64)
    for _ in range(level):
        verts, faces = _subdivide(verts, faces)
    return verts, faces


def corner_edges(faces: np.ndarray) -> np.ndarray:
    """(3F, 2) sorted vertex pairs: edge 01 of every face, then every edge 12, then 20."""
    return np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), 1)


def _subdivide(verts: np.ndarray, faces: np.ndarray):
    """Midpoint subdivision (SCENE.md 3.2), then every vertex scaled to unit length."""
    unique, inverse = np.unique(corner_edges(faces), axis=0, return_inverse=True)
    mid = len(verts) + inverse.reshape(3, -1)        # rows: edge 01, 12, 20 of every face
    m01, m12, m20 = mid
    v0, v1, v2 = faces.T
    children = [np.stack(c, axis=1) for c in ((v0, m01, m20), (v1, m12, m01), (v2, m20, m12),
                                              (m12, m20, m01))]
    verts = np.concatenate([verts, 0.5 * (verts[unique[:, 0]] + verts[unique[:, 1]])])
    return verts / np.linalg.norm(verts, axis=1, keepdims=True), np.concatenate(children)


@cache
def sphere_mesh(level: int) -> Mesh:
    """The PyTorch3D ico-sphere as a glshade Mesh (cached, so renderers reuse its buffers)."""
    verts, faces = ico_sphere(level)
    material = Material(ambient=1.0, diffuse=0.3, specular=0.2, shininess=64.0)
    # SCENE.md 3.3's area-weighted normals are glshade's own (its 1e-6 length floor never
    # applies on a sphere)
    return Mesh(verts, faces, normals=area_weighted_normals(verts, faces),
                        colors=np.ones_like(verts), material=material,
                        name=f"pytorch3d_ico_sphere{level}")


def camera_for(case: Case) -> Camera:
    """SCENE.md 4: look-at the origin, +Y up; FoV 60 deg, PerspectiveCameras 90 deg (focal
    length 1), orthographic views 2 units high; near 1, far 100."""
    e, a = np.radians(case.elevation), np.radians(case.azimuth)
    eye = case.distance * np.array([np.cos(e) * np.sin(a), np.sin(e), np.cos(e) * np.cos(a)])
    projection: Projection = "orthographic" if case.orthographic else "perspective"
    fov = 90.0 if case.camera == "Perspective" else 60.0
    return Camera(eye=tuple(eye), target=(0, 0, 0), up=(0, 1, 0), fov_y=fov,
                          near=1.0, far=100.0, projection=projection, height=2.0)


def scene_for(case: Case) -> Scene:
    """The full glshade scene of ``case`` (SCENE.md 2 and 5)."""
    light = PointLight(position=(0.0, 0.0, case.light_z), intensity=1.0,
                               attenuation=(1.0, 0.0, 0.0))
    return Scene(meshes=[sphere_mesh(case.level)], lights=[light],
                         camera=camera_for(case), ambient=0.5, background=0.0,
                         specular_model="phong")


def render_case(case: Case, backend: str = "gl", renderer=None) -> Frame:
    """Render ``case`` at 512 x 512; ``renderer`` (a glshade.Renderer) is reused when given."""
    if backend == "gl" and renderer is not None:
        return renderer.render(scene_for(case), case.shading, depth=False)
    return render(scene_for(case), case.shading, SIZE, backend=backend, depth=False)


def window_vertices(case: Case, size=SIZE) -> np.ndarray:
    """(V, 2) float64 GL window (x, y) of the mesh vertices (x right, y up, in pixels),
    projected here in float64 (the GL pipeline agrees to ~3e-5 px)."""
    cam = camera_for(case)
    eye = np.asarray(cam.eye)
    f = -eye / np.linalg.norm(eye)
    s = np.cross(f, cam.up)
    s /= np.linalg.norm(s)
    u = np.cross(s, f)
    rel = sphere_mesh(case.level).positions - eye
    x, y, depth = rel @ s, rel @ u, rel @ f        # eye x, y; depth = -z_eye > 0
    if case.orthographic:
        ndc = np.stack([x, y], 1) / (cam.height / 2)
    else:
        t = np.tan(np.radians(cam.fov_y) / 2)
        ndc = np.stack([x, y], 1) / (t * depth[:, None])
    return (ndc + 1.0) * 0.5 * np.asarray(size, np.float64)

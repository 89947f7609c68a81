"""The texels each fragment of a textured draw reads, for the reference shader: texture
coordinates interpolated perspective-correct (the fragments' barycentrics), the level of
detail of trilinear maps from the 2x2 quad's differences, and the UV tangent frames of a
normal-mapped draw.  Shapes: K selected fragments; colours (K, 3) linear.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from glshade.model.texture import Texture
from glshade.model.uv_tangents import uv_tangents
from glshade.reference import clipper
from glshade.reference.attributes import clipped_attribute, llvmpipe_attribute
from glshade.reference.sampling import level_of_detail, perspective_uv, sample


@dataclass(frozen=True)
class TexelSamples:
    """Per fragment: the diffuse, specular and emissive texels (ones for an absent map), the
    normal map's texel and the interpolated UV tangent frame (None without a normal map), and
    ``ambiguous`` (K,) bool: a nearest-filtered coordinate on a texel boundary."""

    diffuse: np.ndarray
    specular: np.ndarray
    emissive: np.ndarray
    normal: np.ndarray | None
    uv_tangent: np.ndarray | None
    ambiguous: np.ndarray

    @property
    def colors(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(t_d, t_s, t_e), the arguments of ``textured_color``."""
        return self.diffuse, self.specular, self.emissive


def fragment_texels(draw, frags, sel, size: tuple[int, int] | None,
                    clip_of: Callable[[], np.ndarray] | None = None,
                    zero_to_one: bool = False) -> TexelSamples:
    """The texels of fragments ``sel`` of ``frags`` (faces indexing the whole mesh) of a
    textured ``draw``, in a frame of ``size`` (width, height); ``clip_of()`` gives the mesh's
    (V, 4) clip coordinates (GL's float32 texture coordinates and trilinear maps' level of
    detail need them); ``zero_to_one``: the camera's reversed-Z clip volume (which triangles
    GL clips)."""
    mesh, key = draw.mesh, draw.key
    faces = mesh.faces[frags.face[sel]]
    bary = frags.bary[sel][..., None]
    uv, exact = gl_texture_coordinates(mesh, frags.face[sel], bary, frags.pixel[sel], size,
                                       clip_of, zero_to_one)
    ambiguous = np.zeros(len(uv), bool)
    ones = np.ones((len(uv), 3))
    lod_inputs: dict = {}

    def read(texture: Texture | None, used: bool) -> np.ndarray | None:
        nonlocal ambiguous
        if texture is None or not used:
            return None
        lod = None
        if texture.filter == "trilinear":
            if not lod_inputs:
                if clip_of is None or size is None:
                    raise ValueError("a trilinear map needs the frame size and clip coordinates")
                lod_inputs.update(quad_differences(draw, frags, sel, size, clip_of(),
                                                    zero_to_one))
            lod = level_of_detail(texture, lod_inputs["dx"], lod_inputs["dy"])
        texels, near = sample(texture, uv, lod)
        ambiguous = ambiguous | (near & ~exact)
        return texels

    m = mesh.material
    diffuse = read(m.diffuse_map, key.diffuse_map)
    specular = read(m.specular_map, key.specular_map)
    emissive = read(m.emissive_map, key.emissive_map)
    normal = read(m.normal_map, key.normal_map)
    frame = None
    if key.normal_map:
        t = uv_tangents(mesh)
        world = np.concatenate([t[:, :3] @ draw.transform.model_rel[:3, :3].T, t[:, 3:]], 1)
        frame = np.sum(world[faces] * bary, axis=1)
    return TexelSamples(ones if diffuse is None else diffuse,
                        ones if specular is None else specular,
                        ones if emissive is None else emissive, normal, frame, ambiguous)


def gl_texture_coordinates(mesh, face_ids, bary, pixel, size, clip_of, zero_to_one=False
                           ) -> tuple[np.ndarray, np.ndarray]:
    """((K, 2) float64 texture coordinates of fragments at row-major ``pixel`` (K,) of the
    mesh's faces ``face_ids`` (K,), (K,) bool: the coordinate is GL's bit for bit).

    With the frame ``size`` and ``clip_of()`` (the mesh's (V, 4) clip coordinates) given, the
    fragments of triangles GL draws unclipped get llvmpipe's float32 interpolation
    (:func:`glshade.reference.attributes.llvmpipe_attribute`); the others (and all without
    them) the float64 perspective-correct barycentrics ``bary`` (K, 3, 1) applied to the
    float32 corner coordinates.  ``zero_to_one``: the reversed-Z clip volume."""
    def barycentric(sel) -> np.ndarray:
        corners = mesh.uvs[mesh.faces[face_ids[sel]]].astype(np.float32).astype(np.float64)
        return np.sum(corners * bary[sel], axis=1)

    if size is None or clip_of is None or not len(face_ids):
        return barycentric(slice(None)), np.zeros(len(face_ids), bool)
    tri = _Triangles(mesh, face_ids, clip_of(), zero_to_one)
    width = size[0]
    uv = np.empty((len(face_ids), 2))
    exact = tri.at(uv, pixel % width, pixel // width, size)
    if not exact.all():
        uv[~exact] = barycentric(~exact)
    return uv, exact


class _Triangles:
    """The distinct faces of K fragments: ``index`` (K,) into them, their clip coordinates,
    float32 corner texture coordinates and which of them GL draws unclipped."""

    def __init__(self, mesh, face_ids: np.ndarray, clip: np.ndarray, zero_to_one: bool):
        if len(face_ids) >= len(mesh.faces):     # set up every face: cheaper than sorting
            faces, self.index = np.arange(len(mesh.faces)), face_ids
        else:
            faces, self.index = np.unique(face_ids, return_inverse=True)
        corners = mesh.faces[faces]
        self.clip = clip[corners]
        self.uvs = mesh.uvs[corners].astype(np.float32)
        self.zero_to_one = zero_to_one
        self.masks, gone = clipper.clip_masks(self.clip, zero_to_one)
        self.unclipped = (self.masks == 0) & ~gone

    def at(self, out: np.ndarray, px: np.ndarray, py: np.ndarray, size) -> np.ndarray:
        """Write GL's float32 coordinates of the K fragments at pixels (px, py) (K,) into
        ``out`` (K, 2); (K,) bool: those written (all but fragments of triangles the clipper
        leaves nothing of)."""
        done = self.unclipped[self.index]
        if done.any():
            out[done] = llvmpipe_attribute(self.clip, self.uvs, self.index[done], px[done],
                                           py[done], size)
        rest = np.nonzero(~done)[0]
        if not len(rest):
            return done
        rest = rest[np.argsort(self.index[rest], kind="stable")]
        tris, starts = np.unique(self.index[rest], return_index=True)
        for t, sel in zip(tris, np.split(rest, starts[1:]), strict=True):   # one by one: they
            values = clipped_attribute(self.clip[t], self.uvs[t], int(self.masks[t]),  # straddle
                                       px[sel], py[sel], size, self.zero_to_one)   # the volume
            if values is not None:
                out[sel] = values
                done[sel] = True
        return done


def quad_differences(draw, frags, sel, size, clip, zero_to_one: bool = False
                     ) -> dict[str, np.ndarray]:
    """{"dx", "dy"}: (K, 2) texture-coordinate differences across each fragment's 2x2 pixel
    quad (its top-left pixel to the next one in x and in y), from the planes of the fragments'
    triangles over vertices with clip coordinates ``clip`` (V, 4): llvmpipe's float32 values
    where GL draws the triangle unclipped, else float64."""
    width = size[0]
    face_ids = frags.face[sel]
    faces = draw.mesh.faces[face_ids]
    tri = _Triangles(draw.mesh, face_ids, clip, zero_to_one)
    pixel = frags.pixel[sel]
    qx, qy = (pixel % width) & ~1, (pixel // width) & ~1

    def at(dx: int, dy: int) -> np.ndarray:
        uv = np.empty((len(pixel), 2))
        exact = tri.at(uv, qx + dx, qy + dy, size)
        if not exact.all():
            uv[~exact] = perspective_uv(clip[faces[~exact]], draw.mesh.uvs[faces[~exact]],
                                        qx[~exact] + dx, qy[~exact] + dy, size)
        return uv

    origin = at(0, 0)
    return {"dx": at(1, 0) - origin, "dy": at(0, 1) - origin}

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
                    clip_of: Callable[[], np.ndarray] | None = None) -> TexelSamples:
    """The texels of fragments ``sel`` of ``frags`` (faces indexing the whole mesh) of a
    textured ``draw``, in a frame of ``size`` (width, height); ``clip_of()`` gives the mesh's
    (V, 4) clip coordinates (trilinear maps' level of detail needs them)."""
    mesh, key = draw.mesh, draw.key
    faces = mesh.faces[frags.face[sel]]
    bary = frags.bary[sel][..., None]
    uv = np.sum(mesh.uvs[faces] * bary, axis=1)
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
                lod_inputs.update(quad_differences(draw, frags, sel, faces, size, clip_of()))
            lod = level_of_detail(texture, lod_inputs["dx"], lod_inputs["dy"])
        texels, near = sample(texture, uv, lod)
        ambiguous = ambiguous | near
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


def quad_differences(draw, frags, sel, faces, size, clip) -> dict[str, np.ndarray]:
    """{"dx", "dy"}: (K, 2) texture-coordinate differences across each fragment's 2x2 pixel
    quad (its top-left pixel to the next one in x and in y), from the planes of the triangles
    ``faces`` (K, 3) over vertices with clip coordinates ``clip`` (V, 4)."""
    width = size[0]
    clip = clip[faces]
    uvs = draw.mesh.uvs[faces]
    pixel = frags.pixel[sel]
    qx, qy = (pixel % width) & ~1, (pixel // width) & ~1
    at = lambda dx, dy: perspective_uv(clip, uvs, qx + dx, qy + dy, size)
    origin = at(0, 0)
    return {"dx": at(1, 0) - origin, "dy": at(0, 1) - origin}

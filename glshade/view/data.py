"""The data a `glshade view` page embeds, built from a glshade Scene.

Everything the page needs goes into one JSON object: mesh data (base64: float64 positions,
the float32 normals the GL backend uploads, uint32 indices; float32 uvs and UV tangents of
textured meshes), texture maps (their mip levels as glshade.gl.map_textures uploads them, up
to :data:`TEXTURE_BUDGET` texel bytes), the GLSL ES 3.00 text of every
variant a control can reach (made from glshade's own assembled sources by
:mod:`glshade.view.shaders`, keyed by glshade's own :func:`~glshade.plan.variant.variant_key`
on real meshes), camera, lights, the ``Lights`` block layout and the heat-map colours of
:func:`glshade.pixeldiff.heat_rgb`.
"""
from __future__ import annotations

import base64
import warnings
from dataclasses import replace
from typing import Any

import numpy as np

from glshade.gl.map_textures import MAP_UNITS
from glshade.model.lights import DirectionalLight, PointLight, SpotLight
from glshade.model.material import SPECULAR_MODELS
from glshade.model.primitives import icosphere
from glshade.model.scene import SHADINGS, Scene
from glshade.model.uv_tangents import uv_tangents
from glshade.pixeldiff import heat_rgb
from glshade.plan.culling import face_culling
from glshade.plan.lightset import BLOCK_LAYOUT
from glshade.plan.variant import variant_key
from glshade.version import __version__
from glshade.view.shaders import es_program_sources

FORMAT = "glshade-view/1"
ICO_LEVELS = tuple(range(6))      # icosphere subdivisions the tessellation control offers
SLIDER_KS = (0.5, 0.5, 0.5)       # ks the ks slider scales when the material's own is black
SLIDER_NS = 32.0                  # ns behind the "ns > 0" variants when the material's is 0
TEXTURE_BUDGET = 32 * 2 ** 20     # texel bytes a page embeds (mip levels included), pre-base64


def b64(array, dtype: str) -> str:
    """Little-endian bytes of ``array`` as ``dtype``, base64 text."""
    return base64.b64encode(np.ascontiguousarray(array, dtype=dtype).tobytes()).decode("ascii")


def geometry(mesh, textured: bool = False) -> dict:
    """One mesh's buffers as the GL backend uploads them (positions float64: the page
    subtracts ``origin`` in doubles and rounds once, like glshade.gl.upload).  ``textured``:
    also its float32 ``uvs`` and, for a normal map, the float32 UV tangent frames of
    :func:`glshade.model.uv_tangents.uv_tangents` (what glshade.gl.upload uploads)."""
    uvs = tangents = None
    if textured:
        uvs = b64(mesh.uvs, "<f4")
        if mesh.material.normal_map is not None:
            tangents = b64(uv_tangents(mesh), "<f4")
    return {
        "positions": b64(mesh.positions, "<f8"), "origin": [float(x) for x in mesh.origin],
        "normals": b64(mesh.normals, "<f4"), "indices": b64(mesh.faces, "<u4"),
        "colors": b64(mesh.colors, "<f8") if mesh.has_vertex_colors else None,
        "vertex_count": int(len(mesh.positions)), "triangle_count": int(len(mesh.faces)),
        "closed": bool(mesh.is_closed), "uvs": uvs, "uv_tangents": tangents,
    }


def icosphere_level(mesh) -> tuple[int, float] | None:
    """(subdivisions, radius) if ``mesh`` has exactly the geometry of glshade's
    ``icosphere(subdivisions, radius)``, else None."""
    n_v, n_f = len(mesh.positions), len(mesh.faces)
    for level in range(8):
        if n_v != 10 * 4 ** level + 2 or n_f != 20 * 4 ** level:
            continue
        r = np.linalg.norm(mesh.positions, axis=1)
        radius = float(r.mean())
        if radius <= 0 or not np.allclose(r, radius, rtol=1e-9, atol=0):
            return None
        ref = icosphere(level, radius=radius)
        if np.allclose(ref.positions, mesh.positions, rtol=0, atol=1e-12 * radius) and \
                np.array_equal(ref.faces, mesh.faces):
            return level, radius
    return None


def light(x) -> dict:
    """One light as the page's JSON (the page packs it like glshade.plan.lightset)."""
    if type(x) is DirectionalLight:
        return {"kind": "directional", "direction": list(x.direction),
                "intensity": list(x.intensity)}
    out: dict[str, Any] = {"kind": "point" if type(x) is PointLight else "spot",
                           "position": list(x.position),
           "intensity": list(x.intensity), "attenuation": list(x.attenuation)}
    if type(x) is SpotLight:
        out.update(direction=list(x.direction), cos_cutoff=x.cos_cutoff, cutoff=x.cutoff,
                   exponent=x.exponent)
    return out


def material(m) -> dict:
    return {"ke": list(m.emissive), "ka": list(m.ambient), "kd": list(m.diffuse),
            "ks": list(m.specular), "ns": m.shininess, "roughness": m.roughness, "ior": m.ior,
            "fresnel": m.fresnel}


def heat_table() -> dict:
    """glshade's heat-map colours for every (top, error) pair of 8-bit levels: a (256, 256, 3)
    uint8 table, row ``top``, column ``error`` = heat_rgb(error, top); and the colours of
    pixels only image a / only image b covers."""
    errors = np.arange(256).reshape(1, 256)
    lut = np.concatenate([heat_rgb(errors, top) for top in range(256)], axis=0)
    pair = heat_rgb(np.zeros((1, 2)), 1, np.array([[True, False]]), np.array([[False, True]]))
    return {"lut": b64(lut, "u1"), "only_a": pair[0, 0].tolist(), "only_b": pair[0, 1].tolist()}


def slider_meshes(mesh) -> dict[tuple[bool, bool], object]:
    """Real copies of ``mesh`` with the materials the ks and shininess sliders can reach:
    (specular on, ns == 0) -> Mesh.  Only the material differs; geometry is shared."""
    m = mesh.material
    ks = m.specular if any(m.specular) else SLIDER_KS
    out = {}
    with warnings.catch_warnings():    # the original already warned about its geometry
        warnings.simplefilter("ignore")
        for spec in (True, False):
            for ns_zero in (False, True):
                mat = replace(m, specular=ks if spec else (0.0, 0.0, 0.0),
                              shininess=0.0 if ns_zero else (m.shininess or SLIDER_NS))
                out[spec, ns_zero] = mesh.with_material(mat)   # the same arrays
    return out


class _Shaders:
    """The page's programs, one per distinct VariantKey, with short ids."""

    def __init__(self):
        self.ids: dict = {}
        self.sources: dict[str, dict] = {}

    def id_for(self, key) -> str:
        if key not in self.ids:
            sid = f"v{len(self.ids)}"
            src = es_program_sources(key.prelude())
            self.ids[key] = sid
            self.sources[sid] = {"vertex": src["vertex_shader"],
                                 "fragment": src["fragment_shader"],
                                 "prelude": key.prelude(), "key": key.describe()}
        return self.ids[key]


def variants(scene: Scene, mesh, shaders: _Shaders) -> dict[str, str]:
    """"shading|model|specular|ns_zero" -> shader id, for every setting the controls reach."""
    copies = slider_meshes(mesh)
    out = {}
    for model in SPECULAR_MODELS:
        with_model = scene.replace(specular_model=model)
        for (spec, ns_zero), copy in copies.items():
            for shading in SHADINGS:
                key = variant_key(with_model, copy, shading)
                out[f"{shading}|{model}|{int(spec)}|{int(ns_zero)}"] = shaders.id_for(key)
    return out


def mesh_entry(scene: Scene, index: int, geometries: dict, shaders: _Shaders,
               textures: dict) -> dict:
    """The page's record of ``scene.meshes[index]``; adds its geometries to ``geometries``
    and its maps' textures to ``textures`` (id -> :func:`texture_entry`)."""
    mesh = scene.meshes[index]
    textured = bool(mesh.material.maps)
    ico = None if mesh.has_vertex_colors or textured else icosphere_level(mesh)
    own, ico_ids = f"mesh{index}", None
    if ico is not None:
        level, radius = ico
        ico_ids = [f"ico_{radius!r}_{lv}" for lv in ICO_LEVELS]
        for lv, gid in zip(ICO_LEVELS, ico_ids, strict=True):
            if gid not in geometries:
                geometries[gid] = geometry(mesh if lv == level else icosphere(lv, radius=radius))
        if level in ICO_LEVELS:
            own = ico_ids[level]
    if own not in geometries:
        geometries[own] = geometry(mesh, textured)
    matrix = mesh.model_matrix
    assert matrix is not None  # Mesh fills it in (the identity by default)
    return {"name": mesh.name, "model": [float(x) for x in matrix.reshape(-1)],
            "material": material(mesh.material), "geometry": own, "icosphere": ico_ids,
            "ico_level": ico[0] if ico else None, "two_sided": mesh.two_sided,
            "variants": variants(scene, mesh, shaders),
            "cull_auto": face_culling(scene, mesh, "auto")[0],
            "maps": {name: texture_id(t, textures) for name, t in mesh.material.maps.items()}}


def texture_entry(texture) -> dict:
    """One map as glshade.gl.map_textures uploads it: its levels (``Texture.levels()``, all of
    them for trilinear, else level 0) as RGBA rows bottom-up, base64 uint8 or float32, with
    the internal format, wrap mode and filter."""
    levels = texture.levels() if texture.filter == "trilinear" else texture.levels()[:1]
    if texture.eight_bit:
        fmt = "SRGB8_ALPHA8" if texture.colorspace == "srgb" else "RGBA8"
    else:
        fmt = "RGBA32F"
    return {"name": texture.name, "format": fmt, "wrap": texture.wrap, "filter": texture.filter,
            "levels": [{"width": int(lv.shape[1]), "height": int(lv.shape[0]),
                        "texels": b64(lv[::-1], "u1" if texture.eight_bit else "<f4")}
                       for lv in levels]}


def texture_id(texture, textures: dict) -> str:
    """The page's id of ``texture`` (a Texture shared by several maps is embedded once)."""
    for tid, (t, _) in textures.items():
        if t is texture:
            return tid
    tid = f"t{len(textures)}"
    textures[tid] = (texture, texture_entry(texture))
    return tid


def texture_bytes(scene: Scene) -> int:
    """Texel bytes the page would embed for ``scene``'s maps (each Texture once, its mip
    levels included for trilinear), before base64."""
    seen: dict[int, int] = {}
    for m in scene.meshes:
        for t in m.material.maps.values():
            levels = t.levels() if t.filter == "trilinear" else t.levels()[:1]
            seen[id(t)] = sum(lv.nbytes for lv in levels)
    return sum(seen.values())


def within_texture_budget(scene: Scene) -> Scene:
    """``scene`` if its maps' texels fit :data:`TEXTURE_BUDGET`; else ``scene`` with every
    material's texture maps removed and one RenderWarning naming the meshes that had them."""
    from glshade.model.errors import RenderWarning, warn_at_caller

    total = texture_bytes(scene)
    if total <= TEXTURE_BUDGET:
        return scene
    textured = [m for m in scene.meshes if m.material.maps]
    names = ", ".join(repr(m.name) for m in textured[:3]) + \
        (f" and {len(textured) - 3} more" if len(textured) > 3 else "")
    warn_at_caller(f"view: the texture maps' {total:,} texel bytes are over the page's texture "
                   f"budget ({TEXTURE_BUDGET:,} bytes); {names} shown untextured (glshade "
                   "render / compare draw them; downscale the images)", RenderWarning)
    plain = []
    for m in scene.meshes:
        maps: dict[str, Any] = dict.fromkeys(m.material.maps)
        plain.append(m.with_material(replace(m.material, **maps)) if maps else m)
    return scene.replace(meshes=plain)


def page_data(scene: Scene, size: tuple[int, int], title: str = "glshade view") -> dict:
    """The JSON object the page embeds; ``size`` = (width, height) of each panel in pixels.
    Texture maps over the budget are left out (:func:`within_texture_budget`)."""
    scene = within_texture_budget(scene)
    geometries: dict[str, dict] = {}
    textures: dict[str, tuple] = {}
    shaders = _Shaders()
    meshes = [mesh_entry(scene, i, geometries, shaders, textures)
              for i in range(len(scene.meshes))]
    cam = scene.camera
    return {
        "format": FORMAT, "title": title, "glshade_version": __version__,
        "size": [int(size[0]), int(size[1])],
        "background": list(scene.background), "ambient": list(scene.ambient),
        "specular_model": scene.specular_model, "two_sided": scene.two_sided,
        "camera": {"eye": list(cam.eye), "target": list(cam.target), "up": list(cam.up),
                   "fov_y": cam.fov_y, "near": cam.near, "far": cam.far,
                   "projection": cam.projection, "height": cam.height},
        "lights": [light(x) for x in scene.lights],
        "block_layout": [list(group) for group in BLOCK_LAYOUT],
        "meshes": meshes, "geometries": geometries, "shaders": shaders.sources,
        "map_units": dict(MAP_UNITS),
        "textures": {tid: entry for tid, (_, entry) in textures.items()},
        "heat": heat_table(), "ico_levels": list(ICO_LEVELS),
    }

"""The reference backend: float64 NumPy rasterizer + shader following GL's rules.

It consumes the same :class:`~glshade.plan.variant.VariantKey` as the GL backend and the same
lighting twins (:mod:`glshade.lighting`), so GL images can be checked pixel by pixel.
Geometry for *coverage* is computed as GL sees it (float32 inputs, float32 window transform);
everything for *shading* is float64.
"""
from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from glshade.frame import Frame
from glshade.lighting import (
    Surface,
    perturbed_normal,
    safe_normalize,
    shade,
    shade_parts,
    textured_color,
)
from glshade.model.errors import warn_at_caller
from glshade.model.scene import Scene
from glshade.model.validate import check_size
from glshade.plan.culling import LIGHT_THRESHOLD_LEVELS
from glshade.plan.diagnose import warn_empty
from glshade.plan.draws import DepthWarning, plan_draws
from glshade.plan.lightset import light_subset, material_terms
from glshade.plan.options import RenderOptions
from glshade.plan.transforms import FRAMEBUFFER_FLIP, view_depth_from_window
from glshade.reference.raster import TIE_STEPS, clear_depth, rasterize, resolve_depth
from glshade.reference.textures import TexelSamples, fragment_texels
from glshade.reference.zplane import clip_from_local
from glshade.typing import CullMode, ShadingChoice, SizeLike


def clip_coordinates(mesh, transform) -> np.ndarray:
    """(V, 4) clip coordinates of the mesh vertices as the GL vertex stage produces them, bit
    for bit: float32 ``u_mvp * vec4(p, 1.0)`` evaluated column by column, every product and
    sum rounded (:func:`glshade.reference.zplane.clip_from_local`), with y flipped as the GL
    backend draws (transforms.FRAMEBUFFER_FLIP)."""
    local = (mesh.positions - mesh.origin).astype(np.float32)
    return clip_from_local(local, FRAMEBUFFER_FLIP @ transform.mvp).astype(np.float64)


def render_reference(scene: Scene, shading: ShadingChoice = "phong",
                     size: SizeLike = (512, 512), *, depth: bool = False,
                     cull: CullMode = "auto", specialize: bool = True,
                     light_threshold: float = LIGHT_THRESHOLD_LEVELS, max_error: float = 1.0,
                     dtype: str = "float32", srgb: bool = False, light_lists: str = "auto",
                     options: RenderOptions | None = None) -> Frame:
    """Render ``scene`` in NumPy (float64, GL's rasterisation rules) and return a :class:`Frame`.

    The conventions and outputs are those of :meth:`glshade.Renderer.render`, with the same
    draw plan (lights, culling, variant keys).  A uint8 frame is the float frame quantised by
    :meth:`Frame.to_uint8`.

    Parameters
    ----------
    scene : Scene
        What to draw.
    shading : {"phong", "gouraud", "flat", "auto", "adaptive"}
        Where lighting runs.
    size : (width, height) or int
        Image size in pixels (N means N x N).
    depth, cull, specialize, light_threshold, max_error, dtype, srgb, light_lists :
        The fields of :class:`glshade.RenderOptions`, as for :meth:`glshade.Renderer.render`.
    options : RenderOptions or None
        All of them at once (then the other keywords are ignored).

    Returns
    -------
    Frame
        Its ``ambiguous`` marks the pixels where float32 GL may legitimately differ.

    Raises
    ------
    SceneError
        A bad ``size`` or option.
    """
    if options is None:
        options = RenderOptions(shading=shading, depth=depth, cull=cull, specialize=specialize,
                                light_threshold=light_threshold, max_error=max_error,
                                dtype=dtype, srgb=srgb, light_lists=light_lists)
    frame = _render_float(scene, check_size(size), options)
    if options.eight_bit:
        frame.color, frame.srgb = frame.to_uint8(options.srgb), options.srgb
    return frame


def _render_float(scene: Scene, size: tuple[int, int], options: RenderOptions) -> Frame:
    """The float32 frame of ``scene`` (steps: plan, rasterize every draw, resolve depth
    across draws, shade each draw's winning fragments, mark the ambiguous pixels)."""
    width, height = size
    scene = scene.framed((width, height))   # a Scene without a camera: fitted to this aspect
    t0 = time.perf_counter()
    plan = plan_draws(scene, (width, height), options)
    mode = scene.camera.depth
    frags = [rasterize(clip_coordinates(d.mesh, d.transform), _faces(d), (width, height),
                       d.cull, mode) for d in plan.draws]
    color = np.broadcast_to(np.asarray(scene.background), (height * width, 3)).copy()
    mask = np.zeros(height * width, dtype=bool)
    zbuf = np.full(height * width, clear_depth(mode))
    ambiguous = np.zeros(height * width, dtype=bool)
    if frags:
        owner = np.concatenate([np.full(len(f.pixel), i) for i, f in enumerate(frags)])
        offsets = np.cumsum([0] + [len(_faces(d)) for d in plan.draws])
        order = np.concatenate([f.face + offsets[i] for i, f in enumerate(frags)])
        all_pixels = np.concatenate([f.pixel for f in frags])
        winners, runner, inexact = resolve_depth(
            np.concatenate([f.z for f in frags]), all_pixels, order, mode,
            np.concatenate([f.exact for f in frags]))
        starts = np.cumsum([0] + [len(f.pixel) for f in frags])
        for i, (draw, f) in enumerate(zip(plan.draws, frags, strict=True)):
            mine = winners[owner[winners] == i] - starts[i]
            px = f.pixel[mine]
            color[px], risky = shade_fragments(scene, draw, _mesh_faces(draw, f), mine,
                                               (width, height))
            mask[px] = True
            zbuf[px] = f.z[mine]
            ambiguous[px] = risky
        ambiguous[all_pixels[winners[inexact]]] = True
        tied = runner >= 0
        warn_depth_ties(plan, scene.camera, owner[winners[tied]], owner[runner[tied]],
                        int(inexact.sum()))
    frame = Frame(color=color.reshape(height, width, 3).astype(np.float32),
                  mask=mask.reshape(height, width), shading=options.shading,
                  backend="reference",
                  keys=tuple(d.key for d in plan.draws), culling=plan.culling,
                  choices=plan.choices, split=plan.split, light_lists=plan.light_lists,
                  ambiguous=ambiguous.reshape(height, width))
    if not mask.any():
        warn_empty(scene, plan, (width, height))
    if options.depth:
        eye = view_depth_from_window(zbuf, scene.camera)
        frame.depth = np.where(mask, eye, np.inf).reshape(height, width).astype(np.float32)
    frame.timings = {"total_ms": 1e3 * (time.perf_counter() - t0)}
    return frame


def _faces(draw) -> np.ndarray:
    """(K, 3) vertex indices of the faces ``draw`` covers (all, or its adaptive part)."""
    return draw.mesh.faces if draw.faces is None else draw.mesh.faces[draw.faces]


def _mesh_faces(draw, frags):
    """``frags`` with face indices into the whole mesh (they index the draw's part)."""
    return frags if draw.faces is None else replace(frags, face=draw.faces[frags.face])


def warn_depth_ties(plan, camera, first: np.ndarray, second: np.ndarray,
                    ambiguous: int = 0) -> None:
    """One DepthWarning naming the meshes (draw indices ``first`` and ``second`` per tied
    pixel) whose nearest fragments lie within TIE_STEPS depth steps (z-fighting), with the
    fixes; ``ambiguous`` of those pixels are marked so (a fragment without exact depth)."""
    if len(first) == 0:
        return
    names = [d.mesh.name for d in plan.draws]
    pairs, counts = np.unique(np.sort(np.stack([first, second], 1), axis=1), axis=0,
                              return_counts=True)
    top = np.argsort(-counts, kind="stable")[:3]
    said = ", ".join(f"{names[a]!r} with itself" if a == b else f"{names[a]!r} and {names[b]!r}"
                     for a, b in pairs[top])
    more = f" (and {len(pairs) - 3} more pairs)" if len(pairs) > 3 else ""
    fix = "bring the far plane nearer or raise near" + (
        "" if camera.depth == "reversed" else ", or use Camera(depth=\"reversed\")")
    marked = (f"; {ambiguous:,} of them, with no exact depth, are marked ambiguous"
              if ambiguous else "")
    warn_at_caller(f"z-fighting: {len(first):,} pixels where {said}{more} lie within "
                   f"{TIE_STEPS} depth steps of each other (which one shows is decided by "
                   f"the rounding of float32 depth and flips with the view{marked})"
                   f": remove duplicate or coincident faces, {fix}", DepthWarning)


# How close (in N.L, -L.D or R.V) to a discontinuity of the model a float32 evaluation may land
# on the other side of it: per fragment (interpolated normals carry ~3e-5 error, accuracy.md
# 1.6) and per vertex or face (float32 arithmetic on exact inputs).
FRAGMENT_EPS, VERTEX_EPS = 1e-4, 1e-6


def unstable(P, N, V, lights, key, ns: float, eps: float) -> np.ndarray:
    """(...,) bool: shading within ``eps`` of a jump of the model -- the specular gate at
    N.L = 0, a spot cone's edge, R.V (or N.H) = 0 with ns < 1 -- where GL and the reference
    may legitimately fall on opposite sides.  Cook-Torrance has no jump at its gate (G <=
    2 N.H N.L / V.H takes S to 0 as N.L -> 0) and clamps N.V instead of zeroing it, so only
    the spot cones count for it."""
    out = np.zeros(np.shape(P)[:-1], dtype=bool)
    gate_jumps = key.specular and key.specular_model != "cook-torrance"
    dirs = [np.broadcast_to(L, np.shape(P)) for L in lights.dir_L]
    dirs += [safe_normalize(pos - P) for pos in lights.point_pos]
    spots = [safe_normalize(pos - P) for pos in lights.spot_pos]
    for i, L in enumerate(spots):
        out |= np.abs(-np.sum(L * lights.spot_dir[i], -1) - lights.spot_cos[i]) < eps
    for L in dirs + spots:
        nl = np.sum(N * L, -1)
        if gate_jumps:
            out |= np.abs(nl) < eps
            if 0 < ns < 1:
                out |= np.abs(np.sum((2 * nl[..., None] * N - L) * V, -1)) < eps
    return out


def shade_fragments(scene, draw, frags, sel, size=None) -> tuple[np.ndarray, np.ndarray]:
    """(K, 3) colours of the selected fragments of one mesh draw, shaded as its key says, and
    (K,) bool marking those whose shading is :func:`unstable` (or whose nearest texel is
    ambiguous); ``size`` (width, height) of the frame, needed by textured draws."""
    texels = fragment_texels(draw, frags, sel, size,
                             lambda: clip_coordinates(draw.mesh, draw.transform),
                             scene.camera is not None and scene.camera.depth == "reversed") \
        if draw.key.textured else None
    if texels is not None:
        color, risky = _shade_textured(scene, draw, frags, sel, texels)
        return color, risky | texels.ambiguous
    return _shade_plain(scene, draw, frags, sel)


def _shade_plain(scene, draw, frags, sel, texels: TexelSamples | None = None,
                 zero_colors: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """:func:`shade_fragments` of an untextured draw; with ``texels``, Phong's per-fragment
    lighting uses them (diffuse map in c, normal map in N, specular / emissive maps through
    shade_parts)."""
    mesh, tr, key, lights = draw.mesh, draw.transform, draw.key, draw.lights
    material = material_terms(mesh.material, scene.ambient)
    local = mesh.positions - mesh.origin
    to_world = lambda p: p @ tr.model_rel[:3, :3].T + tr.model_rel[:3, 3]
    faces = mesh.faces[frags.face[sel]]
    bary = frags.bary[sel][..., None]
    front = frags.front[sel]
    ones = np.ones((len(mesh.positions), 3))
    colors = mesh.colors if key.vertex_colors and mesh.colors is not None else ones
    if zero_colors:      # shade_parts' added part: c = 0
        colors = np.zeros_like(ones)
    ns = material.ns

    lin = tr.model_rel[:3, :3]
    T_v = mesh.tangents @ lin.T if key.brdf_aniso else None   # tangents move with the surface
    if key.shading == "flat":
        P = to_world(local[mesh.faces].mean(axis=1))
        N = safe_normalize(mesh.face_normals @ tr.normal_matrix.T)
        c = colors[mesh.faces].mean(axis=1)
        T = None if T_v is None else (mesh.tangents[mesh.faces].mean(axis=1) @ lin.T)
        risky = unstable(P, N, safe_normalize(-P), lights, key, ns, VERTEX_EPS)
        return (_two_sided_pick(P, N, c, material, lights, key, frags.face[sel], front, T=T),
                risky[frags.face[sel]])
    P_v = to_world(local)
    N_v = safe_normalize(mesh.normals @ tr.normal_matrix.T)
    if key.shading == "gouraud":
        risky = unstable(P_v, N_v, safe_normalize(-P_v), lights, key, ns, VERTEX_EPS)
        return (_two_sided_pick(P_v, N_v, colors, material, lights, key, faces, front, bary,
                                T=T_v),
                risky[faces].any(axis=1))
    P = np.sum(P_v[faces] * bary, axis=1)
    n_lerp = np.sum(N_v[faces] * bary, axis=1)
    N = safe_normalize(n_lerp)
    if key.two_sided:
        N = np.where(front[:, None], N, -N)
    c = np.sum(colors[faces] * bary, axis=1)
    T = None if T_v is None else np.sum(T_v[faces] * bary, axis=1)
    V = safe_normalize(-P)
    if texels is not None and texels.normal is not None:
        N = perturbed_normal(N, texels.uv_tangent, texels.normal)
    parts = texels.colors if texels is not None and (key.specular_map or key.emissive_map) \
        else None
    if texels is not None and parts is None:
        c = c * texels.diffuse
    if draw.tiles is not None:
        color, risky = shade_tiled(P, N, V, c, material, draw, frags.pixel[sel], T)
        if parts is not None:
            added, _ = shade_tiled(P, N, V, 0.0 * c, material, draw, frags.pixel[sel], T)
            color = textured_color(color - added, added, material.ke, *parts)
    else:
        if parts is not None:
            base, added = shade_parts(Surface(P, N, V, c, T), material, lights, key)
            color = textured_color(base, added, material.ke, *parts)
        else:
            color = shade(Surface(P, N, V, c, T), material, lights, key)
        risky = unstable(P, N, V, lights, key, ns, FRAGMENT_EPS)
    # an interpolated normal near zero (opposite vertex normals) has no stable direction
    return color, risky | (np.linalg.norm(n_lerp, axis=1) < 0.1)


def shade_tiled(P, N, V, c, material, draw, pixel, T=None) -> tuple[np.ndarray, np.ndarray]:
    """:func:`shade` and :func:`unstable` of fragments (K, 3) at row-major ``pixel`` (K,) of a
    tiled draw, each summing only its tile's lights (draw.tiles), as the GL fragment stage
    does; tiles with the same list are shaded together (T: tangents (K, 3) or None)."""
    lists, key = draw.tiles, draw.key
    tiles, at = np.unique(lists.tile_of_pixels(pixel), return_inverse=True)
    groups, group_of_tile = _same_lists(lists, tiles)
    group = group_of_tile[at]
    order = np.argsort(group, kind="stable")
    bounds = np.cumsum([0] + list(np.bincount(group, minlength=len(groups))))
    color = np.empty_like(P)
    risky = np.zeros(len(P), dtype=bool)
    for g, (point, spot) in enumerate(groups):
        idx = order[bounds[g]:bounds[g + 1]]
        subset = light_subset(draw.lights, point, spot)
        sub_key = replace(key, n_point=len(point), n_spot=len(spot))
        surface = Surface(P[idx], N[idx], V[idx], c[idx], None if T is None else T[idx])
        color[idx] = shade(surface, material, subset, sub_key)
        risky[idx] = unstable(P[idx], N[idx], V[idx], subset, sub_key, material.ns,
                              FRAGMENT_EPS)
    return color, risky


def _same_lists(lists, tiles) -> tuple[list, np.ndarray]:
    """Distinct (point indices, spot indices) lists among ``tiles`` and each tile's group."""
    seen: dict[tuple[bytes, bytes], int] = {}
    groups: list[tuple[np.ndarray, np.ndarray]] = []
    group_of_tile = np.empty(len(tiles), dtype=np.int64)
    for i, t in enumerate(tiles):
        point, spot = lists.lights_of(int(t))
        tag = (point.tobytes(), spot.tobytes())
        if tag not in seen:
            seen[tag] = len(groups)
            groups.append((point, spot))
        group_of_tile[i] = seen[tag]
    return groups, group_of_tile


def _two_sided_pick(P, N, c, material, lights, key, index, front, bary=None, T=None):
    """Shade at vertices or faces (front, and back with -N when two-sided), then pick per
    fragment by facing; ``bary`` (K, 3, 1) interpolates per-vertex colours (Gouraud); T:
    the tangents at P (anisotropic tables)."""
    V = safe_normalize(-P)
    front_c = shade(Surface(P, N, V, c, T), material, lights, key)
    back_c = shade(Surface(P, -N, V, c, T), material, lights, key) if key.two_sided else front_c

    def at(values):
        return values[index] if bary is None else np.sum(values[index] * bary, axis=1)

    return np.where(front[:, None], at(front_c), at(back_c))


def _shade_textured(scene, draw, frags, sel, texels: TexelSamples):
    """Colours and instability of a textured draw: Phong lights each fragment with the texels
    (:func:`_shade_plain`); flat and Gouraud with a colour map light the faces or vertices in
    the two parts of ``shade_parts`` and combine them per fragment with ``textured_color``."""
    key = draw.key
    if not key.split_lighting:
        return _shade_plain(scene, draw, frags, sel, texels)
    material = material_terms(draw.mesh.material, scene.ambient)
    plain = replace(draw, key=replace(key, specular_map=False, emissive_map=False,
                                      diffuse_map=False))
    full, risky = _shade_plain(scene, plain, frags, sel)
    if not (key.specular or key.emissive):    # shade_parts: added is exactly 0
        return textured_color(full, 0.0 * full, material.ke, *texels.colors), risky
    added, _ = _shade_plain(scene, plain, frags, sel, zero_colors=True)
    return textured_color(full - added, added, material.ke, *texels.colors), risky

"""A vectorised NumPy triangle rasterizer that follows llvmpipe's rules (docs/design.md).

* window coordinates in float32 as llvmpipe computes them (:mod:`glshade.reference.zplane`):
  oow = 1 / clip.w, ndc = clip.xyz * oow, then x_win = fma(ndc.x, W/2, W/2) (and likewise
  y, z_win = fma(ndc.z, 0.5, 0.5); with reversed-Z's glClipControl ZERO_TO_ONE, z_win =
  ndc.z);
* vertices snapped to 1/256 px as llvmpipe's ``calc_fixed_position`` does on x86 (SSE):
  ``(x - 0.5) * 256`` in float32, rounded to nearest with ties to even
  (:func:`glshade.reference.zplane.snap`), and integer (int64) edge functions at pixel
  centres -- so coverage is llvmpipe's exactly, at centres on an edge or one 1/256 step
  beside it too (scripts/llvmpipe_coverage_probe.py);
* a centre exactly on an edge is covered if the edge is a *left* edge or a horizontal *bottom*
  edge in GL window coordinates (y up);
* glshade draws upside down (transforms.FRAMEBUFFER_FLIP), so window row y is image row y
  (row 0 = top) and front faces are *clockwise* in window coordinates -- counter-clockwise in
  the image; a "bottom" edge in window coordinates is a top edge in the image;
* perspective-correct barycentrics from the unsnapped window coordinates;
* triangles clipped as Mesa's clipper does for llvmpipe (:mod:`~glshade.reference.clipper`:
  all six planes, no guard band, float32, emitted as a fan);
* depth from llvmpipe's float32 plane equation, bit for bit (:mod:`~glshade.reference.zplane`)
  (``Fragments.exact`` is False only where a degenerate triangle has no finite plane);
* the depth test: standard depth stores 24-bit units and passes ``less``; reversed-Z stores
  float32 and passes ``greater``.  Either way, at equal stored depth the first drawn wins.

Pixels are addressed as row-major indices into an (H, W) image with row 0 = top.
Clip coordinates passed in must already carry the flip.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from glshade.reference import clipper, zplane

SUBPIXEL_BITS = 8
SUBPIXEL = 1 << SUBPIXEL_BITS
_CHUNK_CANDIDATES = 1 << 21


@dataclass(frozen=True)
class Fragments:
    """Covered samples of a set of triangles, before the depth test.

    pixel: (K,) int64 row-major index (row 0 = top).  face: (K,) int64 original face index.
    bary: (K, 3) float64 perspective-correct barycentrics of the original face's vertices.
    z: (K,) float64 window depth (a float32 value: llvmpipe's plane equation at the pixel).
    exact: (K,) bool, ``z`` is GL's bit for bit (False only without a finite depth plane).
    front: (K,) bool, counter-clockwise in the image.
    Coverage is llvmpipe's exactly (float32 window positions and their snapping are GL's),
    so no pixel is ambiguous by coverage, however near an edge its centre lies.
    """

    pixel: np.ndarray
    face: np.ndarray
    bary: np.ndarray
    z: np.ndarray
    exact: np.ndarray
    front: np.ndarray


def rasterize(clip: np.ndarray, faces: np.ndarray, size: tuple[int, int],
              cull: str = "none", depth: str = "standard") -> Fragments:
    """Fragments of triangles ``faces`` (F, 3) over vertices with clip coordinates (V, 4);
    ``cull`` "back" / "front" drops clockwise / counter-clockwise triangles as GL does;
    ``depth`` is the camera's depth mode ("reversed": ZERO_TO_ONE clip volume and window z)."""
    # 1. Clip as Mesa's clipper does (new triangles keep weights to their face); window
    #    coordinates in float32, as llvmpipe computes them.
    zero_to_one = depth == "reversed"
    width, height = size
    tri_clip, win, weights, face_id = clip_triangles(clip[faces], (width, height), zero_to_one)
    exact = np.ones(len(face_id), dtype=bool)   # but for degenerate planes (below)
    # 3. Rasterise in chunks of about _CHUNK_CANDIDATES candidate pixels (bounded memory).
    parts = [_raster_chunk(win, tri_clip[..., 3], weights, face_id, exact, sl, width, height,
                           cull)
             for sl in _chunks(win, width, height)]
    # 4. Concatenate the chunks' fragments (an empty set when nothing is left).
    if not parts:
        empty = np.zeros(0, np.int64)
        return Fragments(empty, empty, np.zeros((0, 3)), np.zeros(0), np.zeros(0, bool),
                         np.zeros(0, bool))
    return Fragments(*(np.concatenate(arrays) for arrays in zip(*parts, strict=True)))


def window_coordinates(tri_clip: np.ndarray, width: int, height: int,
                       zero_to_one: bool = False) -> np.ndarray:
    """(T, 3, 3) float32 window (x, y, z) from (T, 3, 4) clip coordinates, as llvmpipe does
    it (``zero_to_one``: glClipControl's ZERO_TO_ONE depth mode, z_win = ndc.z); see
    :func:`glshade.reference.zplane.window_from_clip`."""
    return zplane.window_from_clip(tri_clip, width, height, zero_to_one)


def clip_triangles(tri: np.ndarray, size: tuple[int, int], zero_to_one: bool = False):
    """Clip (F, 3, 4) triangles in clip coordinates as Mesa's clipper does for llvmpipe
    (:mod:`glshade.reference.clipper`: every plane of the view volume, no guard band).

    Returns (T, 3, 4) clip coordinates (float64 holding float32 values), (T, 3, 3) float32
    window coordinates (the vertex stage's for kept vertices, the clipper's for new ones),
    (T, 3, 3) barycentric weights of each vertex with respect to its original face and (T,)
    original face indices.  Unclipped triangles come first, in order; vertex order is GL's.
    """
    width, height = size
    masks, gone = clipper.clip_masks(tri, zero_to_one)
    keep = np.nonzero(masks == 0)[0]
    parts = [(tri[keep], window_coordinates(tri[keep], width, height, zero_to_one),
              np.broadcast_to(np.eye(3), (len(keep), 3, 3)), keep)]
    for f in np.nonzero((masks != 0) & ~gone)[0]:   # one by one: they straddle the volume
        c = tri[f].astype(np.float32)
        w = window_coordinates(c[None], width, height, zero_to_one)[0]
        for ct, wt, bt in clipper.clip_triangle(c, w, int(masks[f]), size, zero_to_one):
            parts.append((ct[None].astype(np.float64), wt[None], bt[None], np.array([f])))
    return tuple(np.concatenate(arrays) for arrays in zip(*parts, strict=True))


def _pixel_ranges(fixed_min, fixed_max, limit):
    """First and last pixel index whose centre (256*i + 128) lies in [min, max], clamped."""
    first = -((128 - fixed_min) // SUBPIXEL)  # ceil((min - 128) / 256)
    last = (fixed_max - 128) // SUBPIXEL
    return np.maximum(first, 0), np.minimum(last, limit - 1)


def _chunks(win, width, height):
    """Slices of the triangle list holding about _CHUNK_CANDIDATES candidate pixels each."""
    fixed = zplane.snap(win)
    x0, x1 = _pixel_ranges(fixed[..., 0].min(1), fixed[..., 0].max(1), width)
    y0, y1 = _pixel_ranges(fixed[..., 1].min(1), fixed[..., 1].max(1), height)
    csum = np.cumsum(np.maximum(x1 - x0 + 1, 0) * np.maximum(y1 - y0 + 1, 0))
    start = 0
    while start < len(csum):
        base = csum[start - 1] if start else 0
        end = max(int(np.searchsorted(csum, base + _CHUNK_CANDIDATES, side="right")), start + 1)
        yield slice(start, end)
        start = end


def _raster_chunk(win, clip_w, weights, face_id, exact, sl, width, height, cull):
    """The fields of :class:`Fragments` (in order) for the triangles ``sl`` of ``win``."""
    # 1. This chunk's triangles; their depth planes (llvmpipe's set-up, from the vertices in
    #    their drawn order); vertices snapped to 1/256 px.
    win, clip_w, weights, face_id, exact = win[sl], clip_w[sl], weights[sl], face_id[sl], \
        exact[sl]
    planes = zplane.plane(win)
    exact = exact & np.isfinite(planes).all(axis=0)
    fixed = zplane.snap(win)
    X, Y = fixed[..., 0], fixed[..., 1]
    # 2. Winding from the snapped signed area: facing, then one winding for all.
    area = (X[:, 1] - X[:, 0]) * (Y[:, 2] - Y[:, 0]) - (X[:, 2] - X[:, 0]) * (Y[:, 1] - Y[:, 0])
    front = area < 0   # clockwise in the flipped framebuffer = counter-clockwise in the image
    # make every triangle counter-clockwise in window coordinates (swap vertices 1 and 2)
    order = np.where((area > 0)[:, None], [0, 1, 2], [0, 2, 1])

    def take(a: np.ndarray) -> np.ndarray:
        return np.take_along_axis(a, order.reshape(order.shape + (1,) * (a.ndim - 2)), axis=1)

    X, Y, win, clip_w, weights = take(X), take(Y), take(win), take(clip_w), take(weights)
    # 3. Cull zero-area and culled triangles; the pixel-centre bounding box of the others.
    live = (area != 0) & {"none": True, "back": front, "front": ~front}[cull]
    x0, x1 = _pixel_ranges(X.min(1), X.max(1), width)
    y0, y1 = _pixel_ranges(Y.min(1), Y.max(1), height)
    w_box = np.where(live, np.maximum(x1 - x0 + 1, 0), 0)
    h_box = np.where(live, np.maximum(y1 - y0 + 1, 0), 0)
    # 4. One candidate per (triangle, pixel of its box): triangle index and pixel (px, py).
    counts = w_box * h_box
    tri = np.repeat(np.arange(len(counts)), counts)
    local = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    px = x0[tri] + local % w_box[tri]
    py = y0[tri] + local // w_box[tri]
    # 5. Integer edge functions at the pixel centres, with the left / bottom tie rule.
    cx, cy = px * SUBPIXEL + SUBPIXEL // 2, py * SUBPIXEL + SUBPIXEL // 2
    inside = np.ones(len(tri), dtype=bool)
    for i in range(3):
        j = (i + 1) % 3
        dx, dy = X[:, j] - X[:, i], Y[:, j] - Y[:, i]
        tie_ok = (dy < 0) | ((dy == 0) & (dx > 0))  # left edge, or horizontal bottom edge
        e = dx[tri] * (cy - Y[tri, i]) - dy[tri] * (cx - X[tri, i])
        inside &= (e > 0) | ((e == 0) & tie_ok[tri])
    # 6. Covered samples: perspective-correct barycentrics of the original face, llvmpipe's z.
    tri, px, py = tri[inside], px[inside], py[inside]
    bary_screen = _screen_barycentrics(win[tri].astype(np.float64), px + 0.5, py + 0.5)
    q = bary_screen / clip_w[tri].astype(np.float64)
    b = q / q.sum(axis=1, keepdims=True)
    bary = np.einsum("ki,kij->kj", b, weights[tri])
    z = _depth(planes, win, exact, tri, px, py)
    pixel = py * width + px
    return pixel, face_id[tri], bary, z, exact[tri], front[tri]


def _depth(planes, win, exact, tri, px, py) -> np.ndarray:
    """(K,) float64 window depth of triangles ``tri`` at pixels (px, py): llvmpipe's float32
    plane equation where the triangle is ``exact`` (GL draws it unclipped), else the float64
    screen-linear depth (GL's clipper makes new vertices; this is nearer the true value than
    a float32 plane through the far-away unclipped ones)."""
    a0, dzdx, dzdy = (p[tri] for p in planes)
    z = np.empty(len(tri))
    e = exact[tri]
    z[e] = zplane.interpolate(a0[e], dzdx[e], dzdy[e], px[e], py[e])
    lam = _screen_barycentrics(win[tri[~e]].astype(np.float64), px[~e] + 0.5, py[~e] + 0.5)
    z[~e] = np.sum(lam * win[tri[~e], :, 2].astype(np.float64), axis=1)
    return z


def _screen_barycentrics(w, px, py):
    """(K, 3) screen-space barycentrics of points (px, py) in triangles w (K, 3, >=2)."""
    x, y = w[..., 0], w[..., 1]
    area = (x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0])
    lam = np.empty((len(px), 3))
    for i in range(3):
        j, k = (i + 1) % 3, (i + 2) % 3
        lam[:, i] = (x[:, k] - x[:, j]) * (py - y[:, j]) - (y[:, k] - y[:, j]) * (px - x[:, j])
    return lam / np.where(area == 0, 1.0, area)[:, None]


def depth_units(z_window: np.ndarray) -> np.ndarray:
    """Window depth quantised as llvmpipe's 24-bit depth buffer stores it (float32 multiply
    by 2^24 - 1, round to nearest even: :func:`glshade.reference.zplane.unorm24`)."""
    return zplane.unorm24(z_window)


def depth_key(z_window: np.ndarray, depth: str = "standard",
              exact: np.ndarray | None = None) -> np.ndarray:
    """The stored depth as a key where the smaller one passes the depth test: 24-bit units
    (standard, ``less``) or minus the float32 value (reversed-Z, ``greater``).  ``exact``
    (bool, like ``z_window``; None: all) marks llvmpipe's float32 z, stored as llvmpipe does
    (:func:`depth_units`); the others (float64 depth of triangles GL clips) are rounded once,
    to the nearest 24-bit unit."""
    if depth == "reversed":
        return -np.clip(z_window, 0.0, 1.0).astype(np.float32).astype(np.float64)
    if exact is None:
        return depth_units(z_window)
    return np.where(exact, depth_units(z_window),
                    np.rint(np.clip(z_window, 0.0, 1.0) * float(zplane.UNORM24_MAX)))


def clear_depth(depth: str = "standard") -> float:
    """The window depth a cleared depth buffer holds: 1 (standard) or 0 (reversed-Z)."""
    return 0.0 if depth == "reversed" else 1.0


def resolve_depth(z_window: np.ndarray, pixel: np.ndarray, order: np.ndarray,
                  depth: str = "standard", exact: np.ndarray | None = None
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Resolve the depth test of the camera's ``depth`` mode over fragments (K,).

    Fragments are drawn in ``order`` (ascending); at equal stored depth the first drawn wins
    (both ``less`` and ``greater`` are strict), as in GL, and a fragment whose stored depth
    equals the cleared value (the far plane) is not drawn.

    Parameters
    ----------
    z_window : (K,) numpy.ndarray of float
        Window depth of each fragment (llvmpipe's float32 value where ``exact``).
    pixel, order : (K,) numpy.ndarray of int
        Row-major pixel index and draw order of each fragment.
    depth : {"standard", "reversed"}
        The camera's depth mode.
    exact : (K,) numpy.ndarray of bool or None
        Whether each fragment's stored depth is GL's bit for bit (None: all are).

    Returns
    -------
    winners : (W,) numpy.ndarray of int
        Indices of the fragments that pass, one per covered pixel.
    runner : (W,) numpy.ndarray of int
        Each winner's runner-up where the two lie within :data:`TIE_STEPS` stored depth steps
        of each other (z-fighting), else -1.
    ambiguous : (W,) numpy.ndarray of bool
        Winners whose close runner-up (above) is not exact, or that are not exact themselves
        (a degenerate triangle's depth is only estimated), so GL may keep the other fragment.
        Between exact fragments the reference keeps GL's.
    """
    exact = np.ones(len(z_window), dtype=bool) if exact is None else np.asarray(exact, bool)
    key = depth_key(z_window, depth, exact)
    idx = np.lexsort((order, key, pixel))
    first = np.ones(len(idx), dtype=bool)
    first[1:] = pixel[idx[1:]] != pixel[idx[:-1]]
    winners = np.nonzero(first)[0]
    runner = np.full(len(winners), -1)
    has_second = winners + 1 < len(idx)
    has_second[has_second] = ~first[winners[has_second] + 1]
    a, b = idx[winners[has_second]], idx[winners[has_second] + 1]
    close = key[b] - key[a] <= TIE_STEPS * depth_unit(z_window[a], depth)
    runner[np.nonzero(has_second)[0][close]] = b[close]
    ambiguous = np.zeros(len(winners), dtype=bool)
    ambiguous[np.nonzero(has_second)[0][close]] = ~(exact[a] & exact[b])[close]
    # a fragment no nearer than the cleared buffer (at the far plane) fails the test too
    drawn = key[idx[first]] < depth_key(np.array([clear_depth(depth)]), depth)[0]
    return idx[first][drawn], runner[drawn], ambiguous[drawn]


#: stored depth steps (24-bit units, or float32 ulps under reversed-Z) within which two
#: fragments z-fight (the DepthWarning: which one shows is decided by float32 rounding), and
#: within which an inexact fragment (no finite depth plane) leaves a pixel ambiguous.  Exact
#: fragments -- every other one -- resolve as in GL whatever their separation.
TIE_STEPS = 3


def depth_unit(z_window: np.ndarray, depth: str = "standard") -> np.ndarray:
    """One stored depth step at window depth ``z_window``, in :func:`depth_key` units: 1
    (24-bit units) or the float32 spacing at the value (reversed-Z)."""
    if depth == "reversed":
        return np.spacing(np.clip(z_window, 0.0, 1.0).astype(np.float32)).astype(np.float64)
    return np.ones(np.shape(z_window))

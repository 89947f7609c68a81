"""Where a draw's geometry lies per screen tile, for tighter light lists (glshade.plan.tiles).

A fragment of a draw lies on one of its triangles, and its pixel within that triangle's screen
bounding box.  Per tile, the draw's visible points therefore lie in the union of boxes, one per
triangle whose screen box touches the tile, each holding the part of the triangle that
projects into the tile.  A light whose range sphere misses all of them adds exactly 0 to every
fragment of the tile.  All in float64; screen bounds grow by PAD_PX pixels, boxes by a
relative 1e-6 (GL interpolates float32 positions).
"""
from __future__ import annotations

import numpy as np

from glshade.model.camera import Camera
from glshade.plan.transforms import projection_matrix, view_rotation

PAD_PX = 1.0   # pixels added around every screen bound (float32 vertex rounding in GL)


def expand_rects(rects: np.ndarray, cols: int) -> tuple[np.ndarray, np.ndarray]:
    """(tile, owner) pairs: every tile of every inclusive rect (n, 4) = (col0, col1, row0,
    row1) in a grid ``cols`` wide (empty rects: col0 > col1 or row0 > row1 give none)."""
    wide = np.maximum(rects[:, 1] - rects[:, 0] + 1, 0)
    high = np.maximum(rects[:, 3] - rects[:, 2] + 1, 0)
    count = wide * high
    owner = np.repeat(np.arange(len(rects)), count)
    k = np.arange(len(owner)) - np.repeat(np.cumsum(count) - count, count)
    row, col = np.divmod(k, np.maximum(wide[owner], 1))
    return (rects[owner, 2] + row) * cols + rects[owner, 0] + col, owner


def pixel_rects(px: np.ndarray, py: np.ndarray, size: tuple[int, int], tile: int) -> np.ndarray:
    """(n, 4) inclusive tile rects of pixel intervals px, py (n, 2) (x right, y down), padded
    by PAD_PX and clipped to the screen; an interval off screen gives an empty rect."""
    out = []
    for lo_hi, extent in ((px, size[0]), (py, size[1])):
        last = -(-extent // tile) - 1
        lo = np.floor(np.nan_to_num(lo_hi[:, 0] - PAD_PX, nan=0.0) / tile)
        hi = np.floor(np.nan_to_num(lo_hi[:, 1] + PAD_PX, nan=0.0) / tile)
        off = (lo_hi[:, 1] + PAD_PX < 0) | (lo_hi[:, 0] - PAD_PX > extent)
        lo, hi = np.clip(lo, 0, last), np.clip(hi, 0, last)
        out += [np.where(off, 1, lo), np.where(off, 0, hi)]
    return np.column_stack(out).astype(np.int64)


def geometry_boxes(points_view: np.ndarray, faces: np.ndarray, camera: Camera,
                   size: tuple[int, int], tile: int) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) (n_tiles, 3): per tile, a view-space box (x, y, depth) holding every point of
    triangles ``faces`` (F, 3) over ``points_view`` (V, 3; x right, y up, looking down -z)
    that projects into the tile; lo > hi where no triangle's screen box touches it.

    Per (triangle, tile) pair the box is the triangle's vertex box, cut down (where the
    triangle's plane meets all four corner rays of the padded tile on one side) to the box of
    those four plane points: the triangle's part inside the tile lies in their hull."""
    w, h = size
    cols, rows = -(-w // tile), -(-h // tile)
    rects, whole = triangle_rects(points_view, faces, camera, size, tile)
    rects[whole] = (0, cols - 1, 0, rows - 1)
    tiles, tri = expand_rects(rects, cols)
    tri_v = points_view[faces]                                   # (F, 3, 3)
    lo_t, hi_t = _as_depth(tri_v.min(axis=1), tri_v.max(axis=1))
    corner_lo, corner_hi, ok = _plane_corners(tri_v, tiles, tri, camera, size, tile)
    lo = np.where(ok[:, None], np.maximum(lo_t[tri], corner_lo), lo_t[tri])
    hi = np.where(ok[:, None], np.minimum(hi_t[tri], corner_hi), hi_t[tri])
    margin = 1e-6 * (1.0 + np.abs(lo) + np.abs(hi))              # float32 positions in GL
    out_lo = np.full((cols * rows, 3), np.inf)
    out_hi = np.full((cols * rows, 3), -np.inf)
    for axis in range(3):
        np.minimum.at(out_lo[:, axis], tiles, lo[:, axis] - margin[:, axis])
        np.maximum.at(out_hi[:, axis], tiles, hi[:, axis] + margin[:, axis])
    return out_lo, out_hi


def _as_depth(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """View boxes (x, y, z) -> (x, y, depth = -z)."""
    return (np.column_stack([lo[:, 0], lo[:, 1], -hi[:, 2]]),
            np.column_stack([hi[:, 0], hi[:, 1], -lo[:, 2]]))


def triangle_rects(points_view, faces, camera, size, tile) -> tuple[np.ndarray, np.ndarray]:
    """(F, 4) tile rects of the triangles' screen boxes (empty: wholly before the near or
    beyond the far plane) and (F,) bool: a perspective triangle reaching the near plane, whose
    projection is unbounded."""
    w, h = size
    depth = -points_view[:, 2]
    d = depth[faces]
    dmin, dmax = d.min(axis=1), d.max(axis=1)
    proj = projection_matrix(camera, w / h)
    if camera.projection == "perspective":
        whole = dmin <= camera.near
        safe = np.where(depth > 0, depth, 1.0)
        sx = points_view[:, 0] / safe * proj[0, 0] - proj[0, 2]
        sy = points_view[:, 1] / safe * proj[1, 1] - proj[1, 2]
    else:
        whole = np.zeros(len(faces), dtype=bool)
        sx = points_view[:, 0] * proj[0, 0] + proj[0, 3]
        sy = points_view[:, 1] * proj[1, 1] + proj[1, 3]
    col, row = (sx[faces] + 1.0) * (0.5 * w), (1.0 - sy[faces]) * (0.5 * h)
    rects = pixel_rects(np.column_stack([col.min(1), col.max(1)]),
                        np.column_stack([row.min(1), row.max(1)]), size, tile)
    gone = (dmax < camera.near) | (dmin > camera.far)
    rects[gone] = (1, 0, 1, 0)
    return rects, whole & ~gone


def _plane_corners(tri_v, tiles, tri, camera, size, tile):
    """Per (tile, triangle) pair: the (x, y, depth) box of the points where the triangle's
    plane meets the four corner rays of the padded tile, and whether all four meet it on one
    side (else the box is not used)."""
    w, h = size
    cols = -(-w // tile)
    row, col = np.divmod(tiles, cols)
    proj = projection_matrix(camera, w / h)
    px = np.column_stack([col, col + 1]) * tile + np.array([-PAD_PX, PAD_PX])
    py = np.column_stack([row + 1, row]) * tile + np.array([PAD_PX, -PAD_PX])
    x_ndc, y_ndc = px * (2.0 / w) - 1.0, 1.0 - py * (2.0 / h)
    v0, v1, v2 = tri_v[tri, 0], tri_v[tri, 1], tri_v[tri, 2]
    n = np.cross(v1 - v0, v2 - v0)
    d0 = np.sum(n * v0, axis=1)
    points, denoms = [], []
    for i in range(2):
        for j in range(2):
            if camera.projection == "perspective":
                sx = (x_ndc[:, i] + proj[0, 2]) / proj[0, 0]
                sy = (y_ndc[:, j] + proj[1, 2]) / proj[1, 1]
                origin, ray = np.zeros((len(tri), 3)), np.column_stack([sx, sy, -np.ones_like(sx)])
            else:
                x = (x_ndc[:, i] - proj[0, 3]) / proj[0, 0]
                y = (y_ndc[:, j] - proj[1, 3]) / proj[1, 1]
                origin = np.column_stack([x, y, np.zeros_like(x)])
                ray = np.broadcast_to([0.0, 0.0, -1.0], origin.shape)
            denom = np.sum(n * ray, axis=1)
            with np.errstate(divide="ignore", invalid="ignore"):
                t = (d0 - np.sum(n * origin, axis=1)) / denom
            denoms.append(denom)
            points.append(origin + t[:, None] * ray)
    den = np.array(denoms)
    ok = (np.all(den > 0, axis=0) | np.all(den < 0, axis=0))
    if camera.projection == "perspective":   # the plane in front of the eye along every ray
        ok &= np.all([p[:, 2] < 0 for p in points], axis=0)
    stack = np.array(points)                     # (4, K, 3)
    ok &= np.all(np.isfinite(stack), axis=(0, 2))
    lo, hi = _as_depth(stack.min(axis=0), stack.max(axis=0))
    return lo, hi, ok


def spheres_meet_boxes(centres_view: np.ndarray, radii: np.ndarray, lo: np.ndarray,
                       hi: np.ndarray) -> np.ndarray:
    """(K,) bool per (sphere, box) pair (all (K, 3) / (K,)): the sphere reaches the
    (x, y, depth) box; False for an empty box (lo > hi)."""
    point = np.column_stack([centres_view[:, 0], centres_view[:, 1], -centres_view[:, 2]])
    with np.errstate(invalid="ignore"):
        gap = np.maximum(np.maximum(lo - point, point - hi), 0.0)
        gap2 = np.sum(gap * gap, axis=1)
        return np.all(lo <= hi, axis=1) & ~(gap2 > radii * radii)


def view_points(points_eye_rel: np.ndarray, camera: Camera) -> np.ndarray:
    """(n, 3) eye-relative world points in view space."""
    return np.asarray(points_eye_rel, np.float64).reshape(-1, 3) @ view_rotation(camera)[:3, :3].T

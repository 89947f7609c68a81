"""Tiled light lists: which point and spot lights can reach each screen tile of a draw.

The screen is cut into ``TILE_SIZE``-pixel squares.  Per draw, every point / spot light's
range sphere (an unranged light's is infinite) is bounded conservatively on screen, and the
light goes into each tile its bound touches inside the mesh's own bound.  A light outside its
range adds exactly 0 (the window is 0 from d = range on), so summing a tile's list instead of
every light changes nothing.  Both backends read the same lists: the GL fragment stage from an
RGBA32I texture with ``texelFetch``, the NumPy reference by evaluating the same subset per pixel.

A draw's list data is an (n_texels, 4) int32 array of 4-int texels, self-relative (the GL
backend adds the draw's first texel): texel t < n_tiles is tile t's header (point_start,
n_point, spot_start, n_spot), and the tile's point indices fill texels point_start, ... four
to a texel (one fetch reads four; the last texel is padded with 0), its spot indices likewise
from spot_start.  llvmpipe pays ~20 ns per texelFetch per pixel at 512², so fetches count.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from glshade.model.camera import Camera
from glshade.plan.tile_depth import (
    expand_rects,
    geometry_boxes,
    pixel_rects,
    spheres_meet_boxes,
    view_points,
)
from glshade.plan.transforms import projection_matrix, view_rotation

TILE_SIZE = 8            # pixels per tile side
LIGHT_LISTS = ("auto", "tiled", "all")
TILED_MIN_LIGHTS = 8     # light_lists="auto" tiles a fragment-lit draw with >= this many point /
TILED_MAX_FRACTION = 0.5  # spot lights whose mean list is <= this fraction of them
EMPTY = np.array([0, -1, 0, -1], dtype=np.int64)   # a rect that touches no tile


@dataclass(frozen=True)
class TileLists:
    """One draw's light lists.  data: (n_texels, 4) int32 as the module says;
    cols, rows: the tile grid; width: image width in pixels; n_lights: point + spot lights
    binned; bound: the mesh's tile rect (col0, col1, row0, row1); tile: pixels per side."""

    data: np.ndarray
    cols: int
    rows: int
    width: int
    n_lights: int
    bound: tuple[int, int, int, int]
    tile: int = TILE_SIZE

    @property
    def n_tiles(self) -> int:
        return self.cols * self.rows

    def header(self) -> np.ndarray:
        """(n_tiles, 4) int32: (point_start, n_point, spot_start, n_spot) per tile."""
        return self.data[:self.n_tiles]

    def lengths(self) -> np.ndarray:
        """(n_tiles,) point + spot lights in each tile's list."""
        return self.data[:self.n_tiles, 1] + self.data[:self.n_tiles, 3]

    def tile_of_pixels(self, pixel: np.ndarray) -> np.ndarray:
        """(K,) tile index of row-major pixel indices (row 0 = top)."""
        row, col = np.divmod(np.asarray(pixel), self.width)
        return (row // self.tile) * self.cols + col // self.tile

    def lights_of(self, tile: int) -> tuple[np.ndarray, np.ndarray]:
        """(point indices, spot indices) into the draw's LightSet for one tile."""
        point_start, n_point, spot_start, n_spot = (int(x) for x in self.header()[tile])
        flat = self.data.reshape(-1)
        return (flat[4 * point_start:4 * point_start + n_point],
                flat[4 * spot_start:4 * spot_start + n_spot])


@dataclass(frozen=True)
class TileStats:
    """What a tiled draw's lists hold: point / spot lights binned, tiles the mesh's bound
    covers (of ``n_tiles``), and the mean and max list length over those tiles."""

    draw: int
    lights: int
    tiles: int
    n_tiles: int
    mean: float
    max: int
    tile: int = TILE_SIZE

    def __str__(self) -> str:
        return (f"mesh {self.draw}: {self.lights} lights binned into {self.tiles} of "
                f"{self.n_tiles} {self.tile}-px tiles, list mean {self.mean:.1f}, max {self.max}")


def sphere_rects(centres: np.ndarray, radii: np.ndarray, camera: Camera,
                 size: tuple[int, int], tile: int = TILE_SIZE) -> np.ndarray:
    """(n, 4) int64 inclusive tile ranges (col0, col1, row0, row1) of the screen bounds of
    spheres (centres (n, 3) eye-relative world, radii (n,) world units, inf allowed); a
    sphere wholly before the near plane, beyond the far plane or off screen gets col0 > col1.
    A sphere that reaches the near plane (or the eye) gets every tile: its projection is
    unbounded.  Perspective bounds are the tangent planes through the eye, exact up to
    PAD_PX."""
    w, h = size
    centres = np.asarray(centres, np.float64).reshape(-1, 3)
    r = np.asarray(radii, np.float64).reshape(-1)
    v = centres @ view_rotation(camera)[:3, :3].T
    depth = -v[:, 2]
    proj = projection_matrix(camera, w / h)
    gone = (depth + r < camera.near) | (depth - r > camera.far)
    if camera.projection == "perspective":
        whole = depth - r <= camera.near
        x = _tangent_slopes(v[:, 0], depth, r, whole) * proj[0, 0] - proj[0, 2]
        y = _tangent_slopes(v[:, 1], depth, r, whole) * proj[1, 1] - proj[1, 2]
    else:
        whole = ~np.isfinite(r)
        x = (v[:, 0, None] + np.array([-1.0, 1.0]) * r[:, None]) * proj[0, 0] + proj[0, 3]
        y = (v[:, 1, None] + np.array([-1.0, 1.0]) * r[:, None]) * proj[1, 1] + proj[1, 3]
    with np.errstate(invalid="ignore"):
        out = pixel_rects((x + 1.0) * (0.5 * w), (1.0 - y[:, ::-1]) * (0.5 * h), size, tile)
    n_cols, n_rows = -(-w // tile), -(-h // tile)
    out[whole] = (0, n_cols - 1, 0, n_rows - 1)
    out[gone] = EMPTY
    return out


def _tangent_slopes(a: np.ndarray, depth: np.ndarray, r: np.ndarray,
                    whole: np.ndarray) -> np.ndarray:
    """(n, 2) min / max of a/depth over each sphere (a: the centre's view x or y): the lines
    a = s * depth through the eye tangent to the circle, s = (a z -+ r sqrt(a^2 + z^2 - r^2))
    / (z^2 - r^2); rows where ``whole`` (z <= r possible) are left as NaN."""
    z = np.where(whole, np.nan, depth)
    rr = np.where(whole, np.nan, r)
    root = rr * np.sqrt(a * a + z * z - rr * rr)
    denom = z * z - rr * rr
    return np.column_stack([(a * z - root) / denom, (a * z + root) / denom])


def bin_lights(rects: np.ndarray, n_point: int, bound: np.ndarray, size: tuple[int, int],
               tile: int = TILE_SIZE, meets=None) -> TileLists:
    """The lists of one draw: rects (n_point + n_spot, 4) from :func:`sphere_rects` (points
    first), clipped to ``bound`` (4,), the mesh's own rect, and kept where ``meets(tiles,
    lights)`` (a finer test of (tile, light) pairs, or None); each list sorted, points first."""
    w, h = size
    cols, rows = -(-w // tile), -(-h // tile)
    clipped = np.column_stack([np.maximum(rects[:, 0], bound[0]),
                               np.minimum(rects[:, 1], bound[1]),
                               np.maximum(rects[:, 2], bound[2]),
                               np.minimum(rects[:, 3], bound[3])])
    tiles, light = expand_rects(clipped, cols)
    if meets is not None and len(tiles):
        keep = meets(tiles, light)
        tiles, light = tiles[keep], light[keep]
    order = np.argsort(tiles * max(len(rects), 1) + light, kind="stable")
    tiles, light = tiles[order], light[order]
    data = pack_lists(tiles, light, n_point, cols * rows)
    c0, c1, r0, r1 = (int(b) for b in bound)
    return TileLists(data, cols, rows, w, len(rects), (c0, c1, r0, r1), tile)


def pack_lists(tiles: np.ndarray, light: np.ndarray, n_point: int, n_tiles: int) -> np.ndarray:
    """(n_texels, 4) int32 list data (module docstring) of (tile, light) pairs sorted by tile,
    then light (lights >= n_point are spots, indexed from n_point)."""
    spot = light >= n_point
    n_p = np.bincount(tiles[~spot], minlength=n_tiles)
    n_s = np.bincount(tiles[spot], minlength=n_tiles)
    texels_p, texels_s = -(-n_p // 4), -(-n_s // 4)
    point_start = n_tiles + np.cumsum(texels_p + texels_s) - (texels_p + texels_s)
    spot_start = point_start + texels_p
    header = np.column_stack([point_start, n_p, spot_start, n_s])
    # position of each entry: its run's first slot plus its rank within the run
    run = tiles * 2 + spot
    first = np.searchsorted(run, run)            # sorted: index of the run's first entry
    rank = np.arange(len(run)) - first
    slot = 4 * np.where(spot, spot_start[tiles], point_start[tiles]) + rank
    total = n_tiles + int((texels_p + texels_s).sum())
    flat = np.zeros(4 * total, dtype=np.int32)
    flat[:4 * n_tiles] = header.reshape(-1)
    flat[slot] = np.where(spot, light - n_point, light)
    return flat.reshape(-1, 4)


def draw_lists(lights, centre: np.ndarray, radius: float, camera: Camera,
               size: tuple[int, int], tile: int = TILE_SIZE, geometry=None) -> TileLists:
    """Bin a draw's point and spot lights (``lights``: its LightSet, eye-relative) into tiles
    inside the screen bound of the mesh's bounding sphere (``centre`` eye-relative); with
    ``geometry`` = (vertices (V, 3) eye-relative world, faces (F, 3)) a light also has to reach
    the tile's geometry (glshade.plan.tile_depth)."""
    centres = np.concatenate([lights.point_pos, lights.spot_pos]).reshape(-1, 3)
    radii = np.concatenate([lights.point_range, lights.spot_range])
    rects = sphere_rects(centres, radii, camera, size, tile)
    bound = sphere_rects(centre[None], np.array([radius]), camera, size, tile)[0]
    if geometry is None:
        return bin_lights(rects, len(lights.point_pos), bound, size, tile)
    lo, hi = geometry_boxes(view_points(geometry[0], camera), geometry[1], camera, size, tile)
    view = view_points(centres, camera)

    def meets(tiles, light):
        return spheres_meet_boxes(view[light], radii[light], lo[tiles], hi[tiles])

    return bin_lights(rects, len(lights.point_pos), bound, size, tile, meets)


def tile_stats(index: int, lists: TileLists) -> TileStats:
    """Summary of one draw's lists: mean and max over the tiles inside the mesh's bound."""
    grid = lists.lengths().reshape(lists.rows, lists.cols)
    c0, c1, r0, r1 = lists.bound
    used = grid[r0:r1 + 1, c0:c1 + 1].reshape(-1) if c0 <= c1 and r0 <= r1 else grid[:0, 0]
    mean = float(used.mean()) if len(used) else 0.0
    return TileStats(index, lists.n_lights, len(used), lists.n_tiles, mean,
                     int(used.max(initial=0)), lists.tile)


def tile_draw(draw, camera: Camera, size: tuple[int, int], mode: str):
    """(draw, TileStats or None).  ``mode`` "tiled" gives every fragment-lit (Phong) draw with
    point or spot lights its lists (key.tiled); "auto" does so only where it pays -- at least
    TILED_MIN_LIGHTS of them, some ranged, and a mean list <= TILED_MAX_FRACTION of them (a
    list entry costs ~1.7x a light of the compile-time loop); "all" never.  Vertex-lit draws
    keep their per-mesh light culling."""
    from dataclasses import replace

    key = draw.key
    n = key.n_point + key.n_spot
    if mode == "all" or key.shading != "phong" or n == 0:
        return draw, None
    if mode == "auto" and (n < TILED_MIN_LIGHTS or not key.ranged):
        return draw, None
    centre, radius = draw.mesh.bounding_sphere
    eye = np.asarray(camera.eye, dtype=np.float64)
    lists = draw_lists(draw.lights, centre - eye, radius, camera, size,
                       geometry=draw_geometry(draw))
    stats = tile_stats(draw.index, lists)
    if mode == "auto" and stats.mean > TILED_MAX_FRACTION * n:
        return draw, None
    return replace(draw, key=replace(key, tiled=True), tiles=lists), stats


def draw_geometry(draw) -> tuple[np.ndarray, np.ndarray]:
    """(vertices (V, 3) eye-relative world, faces (F, 3)) of the triangles a draw covers."""
    mesh, m = draw.mesh, draw.transform.model_rel
    local = mesh.positions - mesh.origin
    faces = mesh.faces if draw.faces is None else mesh.faces[draw.faces]
    return local @ m[:3, :3].T + m[:3, 3], faces

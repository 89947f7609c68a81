"""Binning of light range spheres into screen tiles (glshade.plan.tiles): conservative bounds
(checked against points sampled inside each sphere and projected as GL does), spheres that
reach the near plane, lights off screen, and the list layout both backends read."""
import dataclasses

import numpy as np
import pytest

import glshade as gs
from glshade.plan.lightset import pack_lights
from glshade.plan.tiles import (
    TILE_SIZE,
    bin_lights,
    draw_lists,
    sphere_rects,
    tile_draw,
    tile_stats,
)
from glshade.plan.transforms import projection_matrix, view_rotation

SIZE = (200, 150)
COLS, ROWS = -(-SIZE[0] // TILE_SIZE), -(-SIZE[1] // TILE_SIZE)
PERSPECTIVE = gs.Camera(eye=(1, 2, 8), target=(0, 0, 0), up=(0, 1, 0), fov_y=50, near=0.5,
                        far=50)
ORTHOGRAPHIC = gs.Camera(eye=(1, 2, 8), target=(0, 0, 0), up=(0, 1, 0), near=0.5, far=50,
                         projection="orthographic", height=12.0)


def touched_tiles(camera, centre, radius, rng, n=3000):
    """(cols, rows) of the tiles that visible points inside the sphere (eye-relative centre)
    project to: its interior, surface, and the points of its near-plane cap."""
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    pts = np.vstack([centre + d * radius * rng.uniform(0, 1, (n, 1)) ** (1 / 3),
                     centre + d * radius])
    clip = np.hstack([pts, np.ones((len(pts), 1))]) @ \
        (projection_matrix(camera, SIZE[0] / SIZE[1]) @ view_rotation(camera)).T
    seen = (clip[:, 3] > 0) & np.all(np.abs(clip[:, :3]) <= clip[:, 3:], axis=1)
    ndc = clip[seen, :2] / clip[seen, 3:]
    col = np.clip((ndc[:, 0] + 1) / 2 * SIZE[0] // TILE_SIZE, 0, COLS - 1)
    row = np.clip((1 - ndc[:, 1]) / 2 * SIZE[1] // TILE_SIZE, 0, ROWS - 1)
    return col.astype(int), row.astype(int)


def misses(rect, cols, rows) -> int:
    """How many touched tiles lie outside the inclusive rect (col0, col1, row0, row1)."""
    inside = (cols >= rect[0]) & (cols <= rect[1]) & (rows >= rect[2]) & (rows <= rect[3])
    return int(np.count_nonzero(~inside))


@pytest.mark.parametrize("camera", [PERSPECTIVE, ORTHOGRAPHIC], ids=["perspective", "ortho"])
def test_every_tile_a_sphere_touches_is_in_its_rect(camera):
    rng = np.random.default_rng(7)
    centres = rng.uniform(-8, 8, (300, 3))
    radii = rng.uniform(0.05, 3.0, 300)
    eye = np.asarray(camera.eye, float)
    rects = sphere_rects(centres - eye, radii, camera, SIZE)
    touched = 0
    for centre, r, rect in zip(centres - eye, radii, rects, strict=True):
        cols, rows = touched_tiles(camera, centre, r, rng)
        assert misses(rect, cols, rows) == 0, (centre, r, rect)
        touched += len(cols) > 0
    assert touched > 100          # the check saw many visible spheres
    # not vacuous: the bounds are not simply the whole screen
    area = (rects[:, 1] - rects[:, 0] + 1) * (rects[:, 3] - rects[:, 2] + 1)
    assert np.median(area[rects[:, 0] <= rects[:, 1]]) < 0.5 * COLS * ROWS


def test_the_sampling_check_catches_a_rect_one_tile_too_small():
    """Negative control: shrinking each visible rect by one tile on one side is detected."""
    rng = np.random.default_rng(3)
    centre, r = np.array([0.5, 0.0, -8.0]), 1.5
    rect = sphere_rects(centre[None], np.array([r]), PERSPECTIVE, SIZE)[0]
    cols, rows = touched_tiles(PERSPECTIVE, centre, r, rng)
    assert misses(rect, cols, rows) == 0
    assert misses(rect + np.array([1, 0, 0, 0]), cols, rows) > 0
    assert misses(rect - np.array([0, 0, 0, 1]), cols, rows) > 0


@pytest.mark.parametrize("depth", [0.45, 0.5, 0.7, -0.3, -1.0])
def test_spheres_reaching_the_near_plane_get_every_tile(depth):
    """near = 0.5: centres in front of, on, behind the near plane and behind the eye, radius
    reaching past the near plane -- the projection is unbounded, so every tile."""
    camera = gs.Camera(eye=(0, 0, 0), target=(0, 0, -1), up=(0, 1, 0), fov_y=50, near=0.5,
                       far=50)
    centres = np.array([[3.0, 0.0, -depth], [0.0, -2.0, -depth]])
    radii = np.abs(depth - 0.5) + np.array([0.3, 0.01])
    rects = sphere_rects(centres, radii, camera, SIZE)
    assert rects.tolist() == [[0, COLS - 1, 0, ROWS - 1]] * 2
    rng = np.random.default_rng(1)
    for centre, r, rect in zip(centres, radii, rects, strict=True):
        assert misses(rect, *touched_tiles(camera, centre, r, rng)) == 0


@pytest.mark.parametrize("centre, radius, why", [
    ((40.0, 0.0, -10.0), 2.0, "right of the view"),
    ((0.0, -30.0, -10.0), 2.0, "below the view"),
    ((0.0, 0.0, 3.0), 2.0, "behind the eye, short of the near plane"),
    ((0.0, 0.0, -0.2), 0.25, "between the eye and the near plane"),
    ((0.0, 0.0, -60.0), 5.0, "beyond the far plane"),
])
def test_lights_that_cannot_reach_the_view_are_culled(centre, radius, why):
    camera = gs.Camera(eye=(0, 0, 0), target=(0, 0, -1), up=(0, 1, 0), fov_y=50, near=0.5,
                       far=50)
    rect = sphere_rects(np.array([centre]), np.array([radius]), camera, SIZE)[0]
    assert rect[0] > rect[1] or rect[2] > rect[3], why
    lists = bin_lights(rect[None], 1, np.array([0, COLS - 1, 0, ROWS - 1]), SIZE)
    assert lists.lengths().sum() == 0


def test_unranged_lights_are_in_every_tile():
    rects = sphere_rects(np.array([[0.0, 0.0, -5.0]]), np.array([np.inf]), PERSPECTIVE, SIZE)
    assert rects.tolist() == [[0, COLS - 1, 0, ROWS - 1]]


def test_lists_hold_each_light_in_exactly_its_rect_tiles_points_first():
    rects = np.array([[0, 2, 0, 1], [1, 1, 1, 3], [5, 20, 8, 20], [3, 2, 0, 0], [0, 0, 0, 0]])
    bound = np.array([0, 6, 0, 8])                  # the mesh's own rect clips the lights
    lists = bin_lights(rects, 2, bound, SIZE)       # lights 0, 1 point; 2, 3, 4 spot
    for t in range(lists.n_tiles):
        row, col = divmod(t, COLS)
        point, spot = lists.lights_of(t)
        want = [i for i, (c0, c1, r0, r1) in enumerate(rects)
                if max(c0, bound[0]) <= col <= min(c1, bound[1])
                and max(r0, bound[2]) <= row <= min(r1, bound[3])]
        assert list(point) + [2 + s for s in spot] == want, t
    assert lists.lights_of(0)[0].tolist() == [0] and lists.lights_of(0)[1].tolist() == [2]
    T = TILE_SIZE
    pixels = np.array([0, T + 1, T * SIZE[0] + 2 * T + 1])
    assert lists.tile_of_pixels(pixels).tolist() == [0, 1, COLS + 2]


def test_draw_lists_and_stats_of_a_scene():
    lights = [gs.PointLight(position=(x, 0.0, 0.5), range=1.0) for x in (-3.0, 0.0, 3.0)]
    lights += [gs.SpotLight(position=(0.0, 2.0, 0.5), direction=(0, 0, -1), range=1.0),
               gs.PointLight(position=(0.0, 0.0, 2.0))]          # unranged: every tile
    floor = gs.plane(10.0, 4)
    camera = gs.Camera(eye=(0, 0, 10), target=(0, 0, 0), up=(0, 1, 0), fov_y=60)
    scene = gs.Scene(meshes=[floor], lights=lights, camera=camera)
    packed = pack_lights(scene)
    centre, radius = floor.bounding_sphere
    lists = draw_lists(packed, centre - camera.eye, radius, camera, SIZE)
    stats = tile_stats(0, lists)
    assert stats.lights == 5 and stats.max >= 2 and 1.0 <= stats.mean < 2.0
    assert "5 lights binned" in str(stats)
    # the centre tile holds the middle point light and the unranged one, not the side ones
    point, spot = lists.lights_of((ROWS // 2) * COLS + COLS // 2)
    assert sorted(point.tolist()) == [1, 3] and spot.tolist() == []


def test_only_fragment_lit_draws_with_enough_ranged_lights_are_tiled_on_auto():
    from glshade.bench.many_lights import many_light_scene
    from glshade.plan.draws import plan_draws
    from glshade.plan.options import RenderOptions

    scene = many_light_scene(64)
    for shading, mode, want in [("phong", "auto", True), ("phong", "all", False),
                                ("gouraud", "tiled", False), ("phong", "tiled", True)]:
        plan = plan_draws(scene, (160, 120), RenderOptions(shading=shading, light_lists=mode))
        floor = plan.draws[0]
        assert floor.key.tiled is want and (floor.tiles is not None) is want, (shading, mode)
        assert bool(plan.light_lists) is want
    few = many_light_scene(4)
    assert not plan_draws(few, (160, 120)).draws[0].key.tiled   # < 8 lights
    assert plan_draws(few, (160, 120), RenderOptions(light_lists="tiled")).draws[0].key.tiled
    with pytest.raises(gs.SceneError, match="light_lists"):
        plan_draws(few, (160, 120), RenderOptions(light_lists="tiles"))
    gouraud = plan_draws(few, (160, 120), RenderOptions(shading="gouraud")).draws[0]
    draw, stats = tile_draw(gouraud, few.camera, (160, 120), "tiled")
    assert stats is None and not draw.key.tiled


def project_to_tiles(points_eye_rel, camera, size, tile=TILE_SIZE):
    """(K,) tile index of eye-relative points (row 0 = top), -1 where off screen / clipped."""
    clip = np.hstack([points_eye_rel, np.ones((len(points_eye_rel), 1))]) @ \
        (projection_matrix(camera, size[0] / size[1]) @ view_rotation(camera)).T
    seen = (clip[:, 3] > 0) & np.all(np.abs(clip[:, :3]) <= clip[:, 3:], axis=1)
    ndc = clip[:, :2] / np.where(seen, clip[:, 3], 1.0)[:, None]
    col = np.floor((ndc[:, 0] + 1) / 2 * size[0]).astype(int)
    row = np.floor((1 - ndc[:, 1]) / 2 * size[1]).astype(int)
    seen &= (col >= 0) & (col < size[0]) & (row >= 0) & (row < size[1])
    cols = -(-size[0] // tile)
    return np.where(seen, (row // tile) * cols + col // tile, -1)


@pytest.mark.parametrize("mesh_index", [0, 7])
def test_every_light_reaching_a_visible_surface_point_is_in_its_tile(mesh_index):
    """End to end, with the per-tile geometry boxes: points sampled on the floor (0) and on a
    sphere (7) of the benchmark scene; each light within range of a point is in the list of
    the tile the point projects to (perspective, and an orthographic view)."""
    from glshade.bench.many_lights import many_light_scene
    from glshade.plan.draws import plan_draws
    from glshade.plan.options import RenderOptions

    rng = np.random.default_rng(mesh_index)
    base = many_light_scene(256, seed=mesh_index)
    ortho = dataclasses.replace(base.camera, projection="orthographic", height=30.0)
    checked = 0
    for scene in (base, base.replace(camera=ortho)):
        size = (240, 180)
        plan = plan_draws(scene, size, RenderOptions(light_lists="tiled"))
        draw = [d for d in plan.draws if d.index == mesh_index][0]
        from glshade.plan.tiles import draw_geometry

        verts, faces = draw_geometry(draw)
        w = rng.dirichlet(np.ones(3), size=20000)
        tri = rng.integers(0, len(faces), 20000)
        pts = np.einsum("kj,kjd->kd", w, verts[faces[tri]])
        tiles = project_to_tiles(pts, scene.camera, size)
        lights = draw.lights
        d = np.linalg.norm(pts[:, None, :] - lights.point_pos[None], axis=2)
        for k in np.flatnonzero(tiles >= 0):
            reach = np.flatnonzero(d[k] < lights.point_range)
            listed = draw.tiles.lights_of(int(tiles[k]))[0]
            assert np.isin(reach, listed).all(), (k, reach, listed)
            checked += len(reach)
    assert checked > 1000          # many (point, light) pairs were checked
    # and the lists are tight: far fewer than every light
    assert np.mean(draw.tiles.lengths()) < 0.2 * len(lights.point_pos)


def reached_but_unlisted(lists, pts, tiles, lights) -> int:
    """Sample points that a light reaches whose tile's list lacks it."""
    d = np.linalg.norm(pts[:, None, :] - lights.point_pos[None], axis=2)
    bad = 0
    for k in np.flatnonzero(tiles >= 0):
        reach = np.flatnonzero(d[k] < lights.point_range)
        bad += int(not np.isin(reach, lists.lights_of(int(tiles[k]))[0]).all())
    return bad


def test_the_end_to_end_check_catches_a_list_missing_one_light():
    """Negative control for the check above: one reached light dropped from one tile."""
    from glshade.bench.many_lights import many_light_scene
    from glshade.plan.draws import plan_draws
    from glshade.plan.options import RenderOptions
    from glshade.plan.tiles import draw_geometry, pack_lists

    scene, size = many_light_scene(256), (240, 180)
    draw = plan_draws(scene, size, RenderOptions(light_lists="tiled")).draws[0]
    lists = draw.tiles
    verts, faces = draw_geometry(draw)
    rng = np.random.default_rng(0)
    pts = np.einsum("kj,kjd->kd", rng.dirichlet(np.ones(3), 5000),
                    verts[faces[rng.integers(0, len(faces), 5000)]])
    tiles = project_to_tiles(pts, scene.camera, size)
    assert reached_but_unlisted(lists, pts, tiles, draw.lights) == 0
    d = np.linalg.norm(pts - draw.lights.point_pos[:, None], axis=2)   # (lights, K)
    light, k = np.argwhere((d < draw.lights.point_range[:, None]) & (tiles >= 0))[0]
    pairs = [(t, i) for t in range(lists.n_tiles) for i in lists.lights_of(t)[0]
             if (t, i) != (tiles[k], light)]
    t_arr, l_arr = (np.array(x) for x in zip(*pairs, strict=True))
    broken = dataclasses.replace(lists, data=pack_lists(t_arr, l_arr, 256, lists.n_tiles))
    assert reached_but_unlisted(broken, pts, tiles, draw.lights) > 0

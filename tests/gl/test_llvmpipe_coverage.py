"""Coverage is llvmpipe's exactly, at pixel centres on an edge and one 1/256 px step beside one
too, so the reference marks no pixel ambiguous by coverage.

The raster-level tests draw batches of triangles through a pass-through vertex shader, with no
depth test, into a float target holding ``gl_PrimitiveID + 1``, and compare it everywhere with
the last face the reference rasterizer puts at each pixel; the batches put centres exactly on
edges (the fill rule decides), one snapping step beside them, on snapping ties (window
positions on the 1/512 px grid: round-to-nearest-even decides), along shared edges of
T-junction-free meshes of both windings, and on triangles GL clips.  The render-level tests
check glshade's own frames of such meshes: identical masks and no ambiguous pixel.
(scripts/llvmpipe_coverage_probe.py is the longer version, with the snapping rules it rules
out.)"""
import moderngl
import numpy as np
import pytest

import glshade as gs
from glshade.gl.clip_control import set_zero_to_one
from glshade.gl.target import RenderTarget
from glshade.reference import raster, zplane

SIZE = (48, 40)
PASS = "#version 330 core\nin vec4 in_clip;\nvoid main() { gl_Position = in_clip; }\n"
FRAG = ("#version 330 core\nout vec4 f;\n"
        "void main() { f = vec4(float(gl_PrimitiveID + 1), 0.0, 0.0, 1.0); }\n")


def batch(kind, rng, reversed_z):
    """(V, 4) float32 clip coordinates and (F, 3) faces of one batch of ``kind``."""
    scale = np.array(SIZE, float)
    faces = np.arange(60).reshape(20, 3)
    if kind == "ties":        # on the 1/512 px grid: (x - 0.5) * 256 ends in .5 half the time
        win = np.round(rng.uniform(0, 1, (60, 2)) * scale * 512) / 512
    elif kind == "centres":   # at pixel centres, or one 1/256 step off them
        win = rng.integers(0, scale, (60, 2)) + 0.5 + rng.integers(-1, 2, (60, 2)) / 256
    elif kind == "mesh":      # a jittered grid, random diagonals and windings: shared edges
        n = 6
        g = np.stack(np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1)), -1)
        win = g.reshape(-1, 2) * scale
        inner = ((win > 0) & (win < scale)).all(axis=1)
        win[inner] += rng.uniform(-0.3, 0.3, (int(inner.sum()), 2)) * scale / n
        # vertices at pixel centres or one snapping step off: edges run through centres
        win = np.floor(win) + 0.5 + rng.integers(-1, 2, win.shape) / 256
        idx = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
        a, b, c, d = (idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, :-1].ravel(),
                      idx[1:, 1:].ravel())
        diag = (rng.random(len(a)) < 0.5)[:, None]
        faces = np.concatenate([np.where(diag, np.stack([a, b, d], 1), np.stack([a, b, c], 1)),
                                np.where(diag, np.stack([a, d, c], 1), np.stack([b, d, c], 1))])
        flip = rng.random(len(faces)) < 0.5
        faces[flip] = faces[flip][:, ::-1]
        faces = faces[rng.permutation(len(faces))]
    else:                     # "clipped": out to +-1.6 in NDC and past near and far
        win = rng.uniform(-0.3, 1.3, (60, 2)) * scale
    v = len(win)
    lo = 0.0 if reversed_z else -1.0
    z = rng.uniform(lo - 0.3, 1.3, v) if kind == "clipped" else rng.uniform(lo, 1.0, v)
    # a power-of-two w keeps the grids exact; any other w gives full float32 positions
    w = rng.uniform(0.3, 5.0, (v, 1)) if kind == "clipped" else 2.0 ** rng.integers(-1, 3, (v, 1))
    ndc = np.column_stack([win / (scale / 2) - 1, z])
    return np.hstack([ndc * w, w]).astype(np.float32), faces


def reference_ids(clip, faces, depth):
    """(H, W) 1 + the last face the reference rasterizer covers each pixel with (0: none)."""
    f = raster.rasterize(clip.astype(np.float64), faces, SIZE, "none", depth)
    ids = np.zeros(SIZE[0] * SIZE[1], np.int64)
    np.maximum.at(ids, f.pixel, f.face + 1)
    return ids.reshape(SIZE[1], SIZE[0])


def on_edges(clip, faces, depth):
    """Pixel centres lying exactly on an edge of a triangle drawn (after clipping) and
    inside its extent, in 1/256 px fixed point: where only the fill rule decides."""
    _, win, _, _ = raster.clip_triangles(clip[faces].astype(np.float64), SIZE,
                                         depth == "reversed")
    fixed = zplane.snap(win)
    py, px = np.mgrid[0:SIZE[1], 0:SIZE[0]]
    cx, cy = px.ravel() * 256 + 128, py.ravel() * 256 + 128
    hit = np.zeros(cx.shape, bool)
    for i in range(3):
        a, b = fixed[:, i], fixed[:, (i + 1) % 3]
        e = ((b[:, :1] - a[:, :1]) * (cy - a[:, 1:]) - (b[:, 1:] - a[:, 1:]) * (cx - a[:, :1]))
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        within = ((cx >= lo[:, :1]) & (cx <= hi[:, :1]) & (cy >= lo[:, 1:]) & (cy <= hi[:, 1:]))
        hit |= ((e == 0) & within).any(axis=0)
    return int(hit.sum())


def draw_ids(ctx, prog, target, clip, faces, reversed_z):
    """(H, W) 1 + the last primitive GL draws over each pixel (0: none)."""
    vbo = ctx.buffer(np.ascontiguousarray(clip[faces.ravel()]).tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "4f", "in_clip")])
    try:
        target.begin((0, 0, 0))
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        set_zero_to_one(reversed_z)
        try:
            vao.render(moderngl.TRIANGLES)
            ctx.finish()
        finally:
            set_zero_to_one(False)
        return target.read_color()[..., 0].astype(np.int64)
    finally:
        vao.release()
        vbo.release()


@pytest.mark.parametrize("kind", ["ties", "centres", "mesh", "clipped"])
@pytest.mark.parametrize("depth", ["standard", "reversed"])
def test_gl_covers_exactly_what_the_reference_covers(make_renderer, kind, depth):
    renderer = make_renderer(SIZE)
    reversed_z = depth == "reversed"
    rng = np.random.default_rng(["ties", "centres", "mesh", "clipped"].index(kind)
                                + 10 * reversed_z)
    covered = edge = coverage = owner = 0
    with renderer.lock, renderer.ctx as ctx:
        prog = ctx.program(vertex_shader=PASS, fragment_shader=FRAG)
        target = RenderTarget(ctx, SIZE, 1, "f4", depth)
        try:
            for _ in range(8):
                clip, faces = batch(kind, rng, reversed_z)
                gl_ids = draw_ids(ctx, prog, target, clip, faces, reversed_z)
                ref_ids = reference_ids(clip, faces, depth)
                covered += int((gl_ids > 0).sum())
                edge += on_edges(clip, faces, depth)
                coverage += int(((gl_ids > 0) != (ref_ids > 0)).sum())
                owner += int(((gl_ids != ref_ids) & (gl_ids > 0) & (ref_ids > 0)).sum())
        finally:
            prog.release()
            target.release()
    print(f"\n{kind} {depth}: {covered} px covered, {edge} centres exactly on an edge")
    assert covered > 4000, covered
    if kind in ("centres", "mesh"):   # the fill rule is exercised, not just possible
        assert edge > 100, edge
    assert coverage == 0 and owner == 0, (coverage, owner)


def test_snapping_ties_round_to_even_as_sse_does(make_renderer):
    """On the 1/512 px grid the snapping's tie rule shows: round half away from zero (the C
    fallback ``util_iround``) covers other pixels than GL, nearest-even (SSE's cvtps2dq)
    none."""
    renderer = make_renderer(SIZE)
    rng = np.random.default_rng(3)
    exact = away = 0

    def half_away(win):
        f = (np.asarray(win)[..., :2].astype(np.float32) - np.float32(0.5)) * np.float32(256)
        return (np.sign(f) * np.floor(np.abs(f).astype(np.float64) + 0.5)).astype(np.int64) \
            + 128

    with renderer.lock, renderer.ctx as ctx:
        prog = ctx.program(vertex_shader=PASS, fragment_shader=FRAG)
        target = RenderTarget(ctx, SIZE, 1, "f4", "standard")
        try:
            for _ in range(30):
                clip, faces = batch("ties", rng, False)
                covered = draw_ids(ctx, prog, target, clip, faces, False) > 0
                exact += int((covered != (reference_ids(clip, faces, "standard") > 0)).sum())
                snap = zplane.snap
                zplane.snap = half_away
                try:
                    away += int((covered != (reference_ids(clip, faces, "standard") > 0)).sum())
                finally:
                    zplane.snap = snap
        finally:
            prog.release()
            target.release()
    assert exact == 0 and away > 0, (exact, away)


def grid_mesh(n, span, flip_every=3, name="grid"):
    """A T-junction-free (n x n)-quad grid over [-span, span]^2 whose vertices sit on a 1/64
    grid (edges through pixel centres), every ``flip_every``-th triangle wound the other way,
    lit by a diffuse term with no specular gate, so no shading jump marks a pixel."""
    t = np.round(np.linspace(-span, span, n + 1) * 64) / 64
    x, y = np.meshgrid(t, t)
    pos = np.column_stack([x.ravel(), y.ravel(), 0.05 * np.sin(3 * x.ravel() + 2 * y.ravel())])
    idx = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, :-1].ravel(), \
        idx[1:, 1:].ravel()
    faces = np.concatenate([np.stack([a, b, d], 1), np.stack([a, d, c], 1)])
    faces[::flip_every] = faces[::flip_every, ::-1]
    return gs.Mesh(pos, faces, name=name,
                   material=gs.Material(ambient=(0.2, 0.2, 0.3), diffuse=0.6, specular=0))


@pytest.mark.parametrize("close", [False, True], ids=["inside", "clipped"])
@pytest.mark.parametrize("projection", ["orthographic", "perspective"])
@pytest.mark.parametrize("depth", ["standard", "reversed"])
def test_rendered_meshes_have_identical_coverage_and_no_ambiguous_pixel(make_renderer, depth,
                                                                         projection, close):
    """glshade frames of a grid mesh with both windings, its edges through pixel centres (an
    orthographic camera maps the 1/64 grid onto the pixel grid), inside the view or
    overflowing it (clipped): the masks are identical and no pixel is ambiguous."""
    size = (64, 64)
    cam = gs.Camera(eye=(0, 0, 2 if close else 4), target=(0, 0, 0), near=0.5, far=20,
                    depth=depth, projection=projection, height=2.0, fov_y=40)
    scene = gs.Scene(meshes=[grid_mesh(16, 0.75 if not close else 2.0)],
                     lights=[gs.DirectionalLight(direction=(0.3, -0.2, -1))], camera=cam,
                     ambient=1.0, two_sided=True)
    gl = make_renderer(size).render(scene, "flat")
    ref = gs.render_reference(scene, "flat", size)
    report = gs.assert_close(gl, ref)
    assert np.array_equal(gl.mask, ref.mask)
    assert int(ref.ambiguous.sum()) == 0 and report.ambiguous == 0
    assert 0.2 < ref.mask.mean() < 1.0 if not close else ref.mask.mean() == 1.0

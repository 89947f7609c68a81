"""The facts glshade.reference.zplane and glshade.reference.clipper state about llvmpipe's
depth, checked against GL's own depth buffer: random triangles inside the view, drawn one at a
time through glshade's vertex arithmetic (``u_mvp * vec4(p, 1.0)``), store exactly the 24-bit
units and float32 values zplane computes at every covered pixel, and the plausible
alternatives do not; triangles GL clips store what the reference rasterizer computes.
(scripts/llvmpipe_depth_probe.py is the longer version, with every variant it rules out.)"""
import numpy as np
import pytest

from glshade.gl.clip_control import depth_test
from glshade.gl.target import RenderTarget
from glshade.reference import raster, zplane

SIZE = 32
PASS = "#version 330 core\nin vec4 in_clip;\nvoid main() { gl_Position = in_clip; }\n"
VERT = ("#version 330 core\nuniform mat4 u_mvp;\nin vec3 in_position;\n"
        "void main() { gl_Position = u_mvp * vec4(in_position, 1.0); }\n")
FRAG = "#version 330 core\nout vec4 f;\nvoid main() { f = vec4(1.0); }\n"


def triangles(rng, reversed_z, n):
    """n (mvp (4, 4), positions (3, 3) float32) whose clip coordinates lie inside the view."""
    out = []
    while len(out) < n:
        mvp = np.eye(4) + rng.normal(0, 0.3, (4, 4))
        mvp[3] = [0.05, -0.03, 0.4, 2.0] + rng.normal(0, 0.02, 4)
        pos = rng.uniform(-1, 1, (3, 3)).astype(np.float32)
        clip = zplane.clip_from_local(pos, mvp).astype(np.float64)
        ndc = clip[:, :3] / clip[:, 3:]
        if (clip[:, 3] > 0).all() and np.abs(ndc).max() <= 1 and \
                (not reversed_z or ndc[:, 2].min() >= 0):
            out.append((mvp, pos))
    return out


def model(mvp, pos, reversed_z, order="llvmpipe", fused=True, vertex_fused=False):
    """(H, W) stored depth zplane predicts (24-bit units, or float32 values)."""
    clip = zplane.clip_from_local(pos, mvp, fused=vertex_fused)
    win = zplane.window_from_clip(clip[None], SIZE, SIZE, reversed_z)
    a0, dzdx, dzdy = zplane.plane(win, order)
    py, px = np.mgrid[0:SIZE, 0:SIZE]
    z = zplane.interpolate(a0[0], dzdx[0], dzdy[0], px, py, fused=fused)
    return z.astype(np.float64) if reversed_z else zplane.unorm24(z)


@pytest.mark.parametrize("depth", ["standard", "reversed"])
def test_stored_depth_is_zplanes_bit_for_bit(make_renderer, depth):
    renderer = make_renderer((SIZE, SIZE))
    with renderer.lock, renderer.ctx as ctx:
        counts, covered = measure(ctx, depth == "reversed")
    assert covered > 600, covered
    print(f"\n{covered} px: {counts}")
    assert counts["zplane"] == 0, counts
    assert min(v for k, v in counts.items() if k != "zplane") > 0.01 * covered, counts


def measure(ctx, reversed_z):
    """({model: mismatching pixels}, covered pixels) over 60 triangles."""
    prog = ctx.program(vertex_shader=VERT, fragment_shader=FRAG)
    target = RenderTarget(ctx, (SIZE, SIZE), 1, "f4", "reversed" if reversed_z else "standard")
    vbo = ctx.buffer(reserve=36)
    vao = ctx.vertex_array(prog, [(vbo, "3f", "in_position")])
    rng = np.random.default_rng(7)
    counts = {"zplane": 0, "setup as given": 0, "unfused interpolation": 0,
              "fused vertex stage": 0}
    covered = 0
    try:
        for mvp, pos in triangles(rng, reversed_z, 60):
            prog["u_mvp"].write(mvp.astype(np.float32).T.tobytes())
            vbo.write(pos.tobytes())
            target.begin((0, 0, 0))
            with depth_test(ctx, reversed_z):
                vao.render()
            ctx.finish()
            stored = target.read_depth().astype(np.float64)
            if not reversed_z:
                stored = np.rint(stored * zplane.UNORM24_MAX)
            hit = stored != (0.0 if reversed_z else zplane.UNORM24_MAX)
            covered += int(hit.sum())
            for name, kw in (("zplane", {}), ("setup as given", {"order": "as-given"}),
                             ("unfused interpolation", {"fused": False}),
                             ("fused vertex stage", {"vertex_fused": True})):
                counts[name] += int((model(mvp, pos, reversed_z, **kw)[hit] != stored[hit]).sum())
    finally:
        for obj in (vao, vbo, prog):
            obj.release()
        target.release()
    return counts, covered


@pytest.mark.parametrize("depth", ["standard", "reversed"])
def test_clipped_triangles_store_what_the_reference_stores(make_renderer, depth):
    """Triangles reaching past every plane of the view volume: GL clips them (Mesa's clipper,
    no guard band) and stores, pixel for pixel, the coverage and depth the reference
    rasterizer computes with glshade.reference.clipper."""
    renderer = make_renderer((SIZE, SIZE))
    reversed_z = depth == "reversed"
    clear = 0.0 if reversed_z else float(zplane.UNORM24_MAX)
    rng = np.random.default_rng(5)
    covered = clipped = mismatched = 0
    with renderer.lock, renderer.ctx as ctx:
        prog = ctx.program(vertex_shader=PASS, fragment_shader=FRAG)
        target = RenderTarget(ctx, (SIZE, SIZE), 1, "f4", depth)
        vbo = ctx.buffer(reserve=48)
        vao = ctx.vertex_array(prog, [(vbo, "4f", "in_clip")])
        try:
            for _ in range(60):
                ndc = rng.uniform(-1.6, 1.6, (3, 3))
                ndc[:, 2] = rng.uniform(-0.4 if reversed_z else -1.4, 1.4, 3)
                w = rng.uniform(0.3, 5.0, (3, 1))
                clip = np.hstack([ndc * w, w]).astype(np.float32)
                vbo.write(clip.tobytes())
                target.begin((0, 0, 0))
                with depth_test(ctx, reversed_z):
                    vao.render()
                ctx.finish()
                stored = target.read_depth().astype(np.float64)
                if not reversed_z:
                    stored = np.rint(stored * zplane.UNORM24_MAX)
                frags = raster.rasterize(clip.astype(np.float64), np.array([[0, 1, 2]]),
                                         (SIZE, SIZE), "none", depth)
                want = np.full(SIZE * SIZE, clear)
                want[frags.pixel] = np.clip(frags.z, 0, 1) if reversed_z else \
                    raster.depth_units(frags.z)
                covered += int((stored != clear).sum())
                clipped += int(np.abs(ndc).max() > 1)
                mismatched += int((want.reshape(SIZE, SIZE) != stored).sum())
        finally:
            for obj in (vao, vbo, prog):
                obj.release()
            target.release()
    assert clipped > 40 and covered > 5000, (clipped, covered)
    assert mismatched == 0, (mismatched, covered)


def test_unorm24_rounds_to_nearest_even():
    """The float32 product z * (2^24 - 1) is rounded to even at halves (in [0.25, 0.5) the
    product has a half-unit spacing), and z is clamped to [0, 1] first."""
    z = np.float32(4194304.5) / np.float32(16777215)
    p = np.float32(z) * np.float32(16777215)
    assert p % 1 == 0.5
    assert zplane.unorm24(np.float32(z)) == np.rint(p)
    assert zplane.unorm24(np.float32([-0.5, 1.5])).tolist() == [0.0, 16777215.0]


def test_fma32_rounds_once():
    """a * b + c rounded once to float32 (as a fused multiply-add), checked against exact
    rational arithmetic near cancellation, where rounding the float64 sum again could err."""
    from fractions import Fraction

    rng = np.random.default_rng(3)
    a = rng.normal(size=400).astype(np.float32)
    b = rng.normal(size=400).astype(np.float32)
    c = (-(a.astype(np.float64) * b) + rng.normal(size=400) * 1e-7).astype(np.float32)
    got = zplane.fma32(a, b, c)
    for i in range(len(a)):
        true = Fraction(float(a[i])) * Fraction(float(b[i])) + Fraction(float(c[i]))
        near = np.float32(float(true))
        options = (np.nextafter(near, np.float32(-np.inf)), near,
                   np.nextafter(near, np.float32(np.inf)))
        want = min(options, key=lambda v: (abs(Fraction(float(v)) - true),
                                           int(np.float32(v).view(np.int32)) & 1))
        assert got[i] == want, (a[i], b[i], c[i])

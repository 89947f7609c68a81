"""The fact glshade.reference.attributes states: llvmpipe's perspective-correct interpolation
of an ``in vec2`` (GL's texture coordinates), read back from an RGBA32F target, is
llvmpipe_attribute's float32 value bit for bit at every covered pixel of random triangles in
perspective, while the exact (float64) value rounded to float32 is not (it differs at most
pixels, by a few ulps: enough to move u W 256 across a rounding boundary)."""
import numpy as np

from glshade.gl.target import RenderTarget
from glshade.reference.attributes import (
    attribute_planes,
    clipped_attribute,
    llvmpipe_attribute,
    unclipped,
)
from glshade.reference.clipper import clip_masks
from glshade.reference.sampling import perspective_uv

SIZE = 48
VERT = ("#version 330 core\nin vec4 in_clip;\nin vec2 in_uv;\nout vec2 v_uv;\n"
        "void main() { gl_Position = in_clip; v_uv = in_uv; }\n")
FRAG = ("#version 330 core\nin vec2 v_uv;\nout vec4 f;\n"
        "void main() { f = vec4(v_uv, 0.0, 1.0); }\n")


def test_texture_coordinates_are_llvmpipes_bit_for_bit(make_renderer):
    renderer = make_renderer((SIZE, SIZE))
    rng = np.random.default_rng(11)
    covered = exact = rounded = 0
    with renderer.lock, renderer.ctx as ctx:
        prog = ctx.program(vertex_shader=VERT, fragment_shader=FRAG)
        target = RenderTarget(ctx, (SIZE, SIZE), 1, "f4")
        vbo = ctx.buffer(reserve=72)
        vao = ctx.vertex_array(prog, [(vbo, "4f 2f", "in_clip", "in_uv")])
        try:
            for _ in range(30):
                w = rng.uniform(0.5, 4.0, (3, 1))
                ndc = rng.uniform(-0.95, 0.95, (3, 3))
                clip = np.hstack([ndc * w, w]).astype(np.float32)
                uv = rng.uniform(-2.0, 3.0, (3, 2)).astype(np.float32)
                assert unclipped(clip[None])[0]
                vbo.write(np.hstack([clip, uv]).astype(np.float32).tobytes())
                target.begin((0, 0, 0))
                vao.render()
                ctx.finish()
                rgba = target.read_color()        # GL rows as they are: row = window y
                py, px = np.nonzero(rgba[..., 3] > 0)
                got = rgba[py, px, :2]
                mine = llvmpipe_attribute(clip[None], uv[None], np.zeros(len(px), int), px, py,
                                          (SIZE, SIZE))
                f64 = perspective_uv(np.repeat(clip[None].astype(np.float64), len(px), 0),
                                     np.repeat(uv[None].astype(np.float64), len(px), 0),
                                     px, py, (SIZE, SIZE)).astype(np.float32)
                covered += len(px)
                exact += int(np.all(mine == got, axis=1).sum())
                rounded += int(np.all(f64 == got, axis=1).sum())
        finally:
            for obj in (vao, vbo, prog):
                obj.release()
            target.release()
    assert covered > 5000, covered
    assert exact == covered, (exact, covered)
    assert rounded < 0.2 * covered, (rounded, covered)


def test_the_planes_are_set_up_in_float32():
    """attribute_planes gives float32 planes, (3, T, C) and (3, T); a constant attribute's
    plane is that constant times 1/w and the interpolated value is the constant again."""
    clip = np.array([[[0.1, 0.2, 0.0, 1.5], [0.9, -0.4, 0.3, 2.5], [-0.5, 0.8, 0.1, 0.7]]],
                    np.float32)
    values = np.full((1, 3, 2), 0.25, np.float32)
    attr, oow = attribute_planes(clip, values, (SIZE, SIZE))
    assert attr.shape == (3, 1, 2) and oow.shape == (3, 1)
    assert attr.dtype == np.float32 and oow.dtype == np.float32
    at = llvmpipe_attribute(clip, values, np.zeros(4, int), np.array([20, 21, 22, 23]),
                            np.array([24, 24, 25, 25]), (SIZE, SIZE))
    assert np.allclose(at, 0.25, rtol=1e-6, atol=0)


def test_clipped_triangles_interpolate_the_clippers_fan(make_renderer):
    """Triangles reaching past the view volume: GL clips them (new vertices with float32
    attributes) and its v_uv is clipped_attribute's, pixel for pixel."""
    renderer = make_renderer((SIZE, SIZE))
    rng = np.random.default_rng(5)
    covered = exact = clipped = 0
    with renderer.lock, renderer.ctx as ctx:
        prog = ctx.program(vertex_shader=VERT, fragment_shader=FRAG)
        target = RenderTarget(ctx, (SIZE, SIZE), 1, "f4")
        vbo = ctx.buffer(reserve=72)
        vao = ctx.vertex_array(prog, [(vbo, "4f 2f", "in_clip", "in_uv")])
        try:
            for _ in range(30):
                w = rng.uniform(0.3, 5.0, (3, 1))
                ndc = rng.uniform(-1.6, 1.6, (3, 3))
                ndc[:, 2] = rng.uniform(-0.9, 0.9, 3)
                clip = np.hstack([ndc * w, w]).astype(np.float32)
                uv = rng.uniform(-2.0, 3.0, (3, 2)).astype(np.float32)
                mask = int(clip_masks(clip[None])[0][0])
                vbo.write(np.hstack([clip, uv]).astype(np.float32).tobytes())
                target.begin((0, 0, 0))
                vao.render()
                ctx.finish()
                rgba = target.read_color()
                py, px = np.nonzero(rgba[..., 3] > 0)
                if not len(px) or not mask:
                    continue
                mine = clipped_attribute(clip, uv, mask, px, py, (SIZE, SIZE))
                assert mine is not None
                clipped += 1
                covered += len(px)
                exact += int(np.all(mine == rgba[py, px, :2], axis=1).sum())
        finally:
            for obj in (vao, vbo, prog):
                obj.release()
            target.release()
    assert clipped > 15 and covered > 5000, (clipped, covered)
    assert exact == covered, (exact, covered)

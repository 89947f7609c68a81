"""How the fragment stage's light loop costs on llvmpipe: one full-screen
quad at 512^2, N directional diffuse + Blinn lights per pixel, the light data read five ways:

  ubo-const   a std140 uniform block array, loop bound a compile-time constant (glshade today)
  ubo-unroll  the same block, the loop written out by hand (u_L[0], u_L[1], ...)
  ubo-dynamic the same block, loop bound a uniform int (what a per-tile list needs)
  tex-fetch   lights in an RGBA32F texture read with texelFetch, compile-time bound
  list        a per-pixel list: count and light indices from an R32I texture (texelFetch),
              then the block read at those indices -- the tiled-list access pattern

Prints ms per frame (median of 15, after 3 warm-up frames) and ms per light.  Run from the
repository root: ``.venv/bin/python scripts/light_loop_variants.py``.
"""
import os
import statistics
import sys
import time

import numpy as np

import glshade as gs

VERT = """#version 330 core
in vec2 p; out vec2 uv;
void main() { uv = p * 0.5 + 0.5; gl_Position = vec4(p, 0.0, 1.0); }
"""
HEAD = """#version 330 core
in vec2 uv; out vec4 f;
#define N %d
layout(std140) uniform Lights { vec4 u_L[N > 0 ? N : 1]; vec4 u_I[N > 0 ? N : 1]; };
uniform sampler2D u_tex; uniform isampler2D u_list; uniform int u_n;
vec3 term(vec3 n, vec3 L, vec3 I) {
    vec3 h = normalize(L + vec3(0.0, 0.0, 1.0));
    return I * (0.6 * max(dot(n, L), 0.0) + 0.4 * pow(max(dot(n, h), 0.0), 32.0));
}
void main() {
    vec3 n = normalize(vec3(uv * 2.0 - 1.0, 1.0)); vec3 c = vec3(0.0);
"""
BODIES = {
    "ubo-const": "for (int i = 0; i < N; ++i) c += term(n, u_L[i].xyz, u_I[i].xyz);",
    "ubo-unroll": None,   # generated
    "ubo-dynamic": "for (int i = 0; i < u_n; ++i) c += term(n, u_L[i].xyz, u_I[i].xyz);",
    "tex-fetch": "for (int i = 0; i < N; ++i) c += term(n, texelFetch(u_tex, ivec2(i, 0), 0).xyz,"
                 " texelFetch(u_tex, ivec2(i, 1), 0).xyz);",
    "list": "int k = texelFetch(u_list, ivec2(0, 0), 0).r;\n"
            "for (int j = 0; j < k; ++j) { int i = texelFetch(u_list, ivec2(j + 1, 0), 0).r;\n"
            "c += term(n, u_L[i].xyz, u_I[i].xyz); }",
}


def source(kind, n):
    body = BODIES[kind] or "\n".join(f"c += term(n, u_L[{i}].xyz, u_I[{i}].xyz);"
                                     for i in range(n))
    return HEAD % n + body + "\n f = vec4(c, 1.0); }\n"


def frame_ms(ctx, kind, n, fbo, quad_buf, ubo, tex, lst):
    prog = ctx.program(vertex_shader=VERT, fragment_shader=source(kind, n))
    prog["Lights"].binding = 0
    for name, unit in (("u_tex", 1), ("u_list", 2)):
        if name in prog:
            prog[name].value = unit
    if "u_n" in prog:
        prog["u_n"].value = n
    vao = ctx.vertex_array(prog, [(quad_buf, "2f", "p")])
    ubo.bind_to_uniform_block(0)
    tex.use(1)
    lst.use(2)
    fbo.use()
    times = []
    for i in range(18):
        t = time.perf_counter()
        vao.render(mode=ctx.TRIANGLE_STRIP)
        fbo.read(components=4, dtype="f4")
        if i >= 3:
            times.append(1e3 * (time.perf_counter() - t))
    vao.release()
    prog.release()
    return statistics.median(times)


def main():
    counts = [1, 8, 32, 128]
    print(f"load average {os.getloadavg()[0]:.1f}")
    with gs.Renderer((16, 16)) as r, r.ctx as ctx:
        fbo = ctx.simple_framebuffer((512, 512), components=4, dtype="f4")
        quad = ctx.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], "f4").tobytes())
        rng = np.random.default_rng(0)
        L = rng.normal(size=(128, 4)).astype("f4")
        L[:, :3] /= np.linalg.norm(L[:, :3], axis=1, keepdims=True)
        intensity = np.full((128, 4), 1.0 / 128, "f4")
        ubo = ctx.buffer(reserve=2 * 128 * 16)
        tex = ctx.texture((128, 2), 4, np.concatenate([L, intensity]).tobytes(), dtype="f4")
        tex.filter = (ctx.NEAREST, ctx.NEAREST)
        rows = {}
        for n in counts:
            ubo.write(np.concatenate([L[:n], intensity[:n]]).tobytes())
            lst = ctx.texture((n + 1, 1), 1, np.array([n] + list(range(n)), "i4").tobytes(),
                              dtype="i4")
            for kind in BODIES:
                rows[(kind, n)] = frame_ms(ctx, kind, n, fbo, quad, ubo, tex, lst)
            lst.release()
        print("| loop | " + " | ".join(f"{n} lights ms" for n in counts) + " | ms per light |")
        print("|---|" + "---:|" * (len(counts) + 1))
        for kind in BODIES:
            ms = [rows[(kind, n)] for n in counts]
            per = (ms[-1] - ms[0]) / (counts[-1] - counts[0])
            print(f"| {kind} | " + " | ".join(f"{m:.1f}" for m in ms) + f" | {per:.3f} |")
    print(f"load average {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

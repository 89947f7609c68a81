"""The harness of the BRDF-table twin tests (tests/gl/test_brdf_twins.py, test_aniso_twins.py):
a compute shader that runs one GLSL expression of lighting.glsl per row of three vec4 inputs
with a BRDF table bound, and the float32 input helpers both use."""
import numpy as np
from helpers import run_compute

COMPUTE = """#version 430
#include "lighting.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Inputs { vec4 data_in[]; };
layout(std430, binding = 1) writeonly buffer Outputs { vec4 data_out[]; };
uniform int u_count;
void main() {
    int i = int(gl_GlobalInvocationID.x);
    if (i >= u_count) return;
    vec4 a = data_in[3 * i], b = data_in[3 * i + 1], c = data_in[3 * i + 2];
    BODY;
}
"""


def run(renderer, body, inputs, key, table=None):
    """``body`` for each row of ``inputs`` (n, 3, 4) compiled for variant ``key``, with
    ``table`` (a BrdfTable or AnisotropicBrdfTable) bound as u_brdf_table when given."""
    from glshade.gl.brdf_texture import BRDF_TEXTURE_UNIT, BrdfTextures
    from glshade.gl.glsl import assemble

    with renderer.ctx as ctx:
        prog = ctx.compute_shader(assemble(COMPUTE.replace("BODY", body), key.prelude()))
        textures = BrdfTextures(ctx)
        if table is not None:
            textures.get(table).use(BRDF_TEXTURE_UNIT)
            if prog.get("u_brdf_table", None) is not None:   # a body may read no table
                prog["u_brdf_table"].value = BRDF_TEXTURE_UNIT
        out = run_compute(ctx, prog, inputs)
        for obj in (prog, textures):
            obj.release()
        return out


def f32(x):
    """``x`` rounded to float32, as float64 (what the GPU sees)."""
    return np.asarray(x, np.float32).astype(np.float64)


def unit(rng, n):
    """(n, 3) random unit vectors, rounded to float32."""
    v = rng.normal(size=(n, 3))
    return f32(v / np.linalg.norm(v, axis=1, keepdims=True))


def pack(*cols):
    """Columns of up to 4 values each into the (n, 3, 4) float32 rows a, b, c."""
    n = len(cols[0])
    out = np.zeros((n, 3, 4), np.float32)
    for slot, col in enumerate(cols):
        col = np.asarray(col, np.float32).reshape(n, -1)
        out[:, slot, :col.shape[1]] = col
    return out

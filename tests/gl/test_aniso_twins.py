"""The anisotropic-table twins of shaders/lighting.glsl (disk_coordinates via
aniso_coordinates, table_axis, aniso_lookup through the packed RGB32F 3-D texture,
tabulated_brdf_aniso) on the GPU against
glshade.lighting, on the same float32 inputs passed through buffers (never literals)."""
import numpy as np
import table_twins
from table_twins import f32, pack, unit

import glshade as gs
from glshade import lighting
from glshade.gl.brdf_texture import texture_size
from glshade.model.brdf_aniso import AnisotropicBrdfTable

KEY = gs.VariantKey(shading="phong", brdf_table=True, brdf_aniso=True, specular=False)
N = 4096


def run(renderer, body, inputs, table=None, key=KEY):
    return table_twins.run(renderer, body, inputs, key, table)


def random_table(rng, n=9):
    return AnisotropicBrdfTable(rng.uniform(0, 2, (n, n, n, n, 3)))


def test_texture_layout_is_the_c_order_values():
    t = AnisotropicBrdfTable(np.ones((6, 6, 6, 6)))
    assert texture_size(t) == (6, 6, 36)
    assert texture_size(gs.BrdfTable(np.ones((5, 4, 3)))) == (3, 4, 5)


def test_aniso_coordinates(renderer):
    rng = np.random.default_rng(31)
    Nn, T, L, V = unit(rng, N), unit(rng, N), unit(rng, N), unit(rng, N)
    T[:8] = Nn[:8]                      # tangent parallel to N: no azimuth, but finite
    L[8:16] = Nn[8:16]                  # L at the pole: the disk's centre
    inputs = pack(np.hstack([Nn, T[:, :1]]), np.hstack([L, T[:, 1:2]]),
                  np.hstack([V, T[:, 2:3]]))
    body = "data_out[i] = aniso_coordinates(a.xyz, vec3(a.w, b.w, c.w), b.xyz, c.xyz)"
    gpu = run(renderer, body, inputs, random_table(rng))
    cpu = lighting.aniso_coordinates(Nn, T, L, V)
    assert np.isfinite(gpu).all()
    well = np.linalg.norm(np.cross(Nn, T), axis=1) > 0.1   # Gram-Schmidt: error ~ eps / sin
    # dot products, a sqrt and a division: float32 rounding only (no atan)
    np.testing.assert_allclose(gpu[well], cpu[well], atol=1e-6)
    assert np.all(np.abs(gpu[8:16, :2]) < 1e-6)
    assert np.all(np.hypot(gpu[:, 0], gpu[:, 1]) <= 1 + 1e-6)
    # the projection is equal-area: |(a, b)|^2 = 1 - cos(theta) above the horizon
    up = np.sum(Nn * L, 1) > 0
    np.testing.assert_allclose(np.sum(cpu[up, :2] ** 2, 1)[well[up]],
                               1 - np.sum(Nn * L, 1)[up][well[up]], atol=1e-6)  # f32 units


def test_aniso_lookup(renderer):
    rng = np.random.default_rng(32)
    table = random_table(rng)
    c = f32(rng.uniform(-1.1, 1.1, (N, 4)))
    body = "data_out[i] = vec4(aniso_lookup(vec4(a.x, a.y, a.z, b.x)), 0.0)"
    gpu = run(renderer, body, pack(c[:, :3], c[:, 3:]), table)[:, :3]
    cpu = lighting.aniso_lookup(c, table.values)
    np.testing.assert_allclose(gpu, cpu, atol=1e-5, rtol=0)
    assert np.abs(cpu).max() > 1.0
    # exact at a node: the value of that texel
    t = np.linspace(-1, 1, table.n)
    at = lighting.aniso_lookup(np.array([t[3], t[8], t[0], t[4]]), table.values)
    np.testing.assert_allclose(at, table.values[3, 8, 0, 4], rtol=1e-6)
    swapped = AnisotropicBrdfTable(np.swapaxes(table.values, 1, 3).copy())
    off = run(renderer, body, pack(c[:, :3], c[:, 3:]), swapped)[:, :3]
    assert np.abs(off - cpu).max() > 0.1          # the axes are read as documented


def test_tabulated_brdf_aniso(renderer):
    rng = np.random.default_rng(33)
    a, b, c, d = np.meshgrid(*(np.linspace(-1, 1, 16) for _ in range(4)), indexing="ij")
    base = 1.8 + np.cos(3 * a) * np.sin(2 * c + 0.3) + 0.4 * np.cos(2 * (b - d))
    base = base + 0.3 * np.sin(2 * b)
    table = AnisotropicBrdfTable(np.stack([base, 0.8 * base, 1.2 * base], -1))
    Nn, T, L, V = unit(rng, N), unit(rng, N), unit(rng, N), unit(rng, N)
    inputs = pack(np.hstack([Nn, T[:, :1]]), np.hstack([L, T[:, 1:2]]),
                  np.hstack([V, T[:, 2:3]]))
    body = ("data_out[i] = vec4(tabulated_brdf_aniso(a.xyz, vec3(a.w, b.w, c.w), b.xyz, "
            "c.xyz), 0.0)")
    gpu = run(renderer, body, inputs, table)[:, :3]
    cpu = lighting.tabulated_brdf_aniso(Nn, T, L, V, table.values)
    assert np.isfinite(gpu).all() and (cpu > 1.0).sum() > 100
    sin_t = np.linalg.norm(np.cross(Nn, T), axis=1)
    well = sin_t > 1e-2
    np.testing.assert_allclose(gpu[well], cpu[well], atol=3e-5, rtol=0)

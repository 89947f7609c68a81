"""The tabulated-BRDF twins of shaders/lighting.glsl (rusinkiewicz, brdf_lookup through a
texelFetch'd RGB32F 3-D texture, tabulated_brdf) and the Smith masking twins (smith_g1,
cook_torrance with MASKING_SMITH) on the GPU against glshade.lighting, on the same float32
inputs passed through buffers (never literals)."""
import numpy as np
import table_twins
from table_twins import f32, pack, unit

import glshade as gs
from glshade import lighting

KEY = gs.VariantKey(shading="phong", brdf_table=True, specular=False)


def run(renderer, body, inputs, table=None, key=KEY):
    return table_twins.run(renderer, body, inputs, key, table)


def smooth_table(shape=(24, 20, 36)):
    """A smooth positive RGB table (values 0.2..3) with structure along every axis."""
    th, td, pd = np.meshgrid(*(np.linspace(0, 1, n) for n in shape), indexing="ij")
    base = 1.5 + np.cos(3 * th) * np.sin(2 * td + 0.3) + 0.4 * np.cos(2 * np.pi * pd)
    return gs.BrdfTable(np.stack([base, 0.8 * base, 1.2 * base], -1))


N = 4096


def test_rusinkiewicz(renderer):
    rng = np.random.default_rng(21)
    Nn, L, V = unit(rng, N), unit(rng, N), unit(rng, N)
    V[:8] = Nn[:8]
    L[:8] = Nn[:8]                   # H = N and L = H: degenerate, must stay finite
    gpu = run(renderer, "data_out[i] = vec4(rusinkiewicz(a.xyz, b.xyz, c.xyz), 0.0)",
              pack(Nn, L, V))[:, :3]
    cpu = lighting.rusinkiewicz(Nn, L, V)
    assert np.isfinite(gpu).all()
    np.testing.assert_allclose(gpu[:, :2], cpu[:, :2], atol=5e-6)   # measured 3.2e-6 (atan)
    # phi_d is ill-conditioned where theta_h or theta_d is ~0; elsewhere it agrees (mod pi)
    well = (np.sin(cpu[:, 0]) > 1e-2) & (np.sin(cpu[:, 1]) > 1e-2)
    d = np.abs(gpu[well, 2] - cpu[well, 2])
    assert np.minimum(d, np.pi - d).max() < 1e-4
    assert np.all(np.abs(gpu[:8, :2]) < 1e-6)
    assert np.all((gpu[:, 2] >= 0) & (gpu[:, 2] <= np.float32(np.pi)))


def test_brdf_lookup(renderer):
    rng = np.random.default_rng(22)
    table = gs.BrdfTable(rng.uniform(0, 2, (12, 10, 16, 3)))
    angles = f32(np.stack([rng.uniform(-0.1, 1.7, N), rng.uniform(-0.1, 1.7, N),
                           rng.uniform(0, np.pi, N)], -1))
    gpu = run(renderer, "data_out[i] = vec4(brdf_lookup(a.xyz), 0.0)", pack(angles), table)
    cpu = lighting.brdf_lookup(angles, table.values)
    # float32 texel coordinates carry ~n * 6e-8 of error; the table moves by up to 2 per bin
    np.testing.assert_allclose(gpu[:, :3], cpu, atol=2e-5, rtol=0)
    assert np.abs(cpu).max() > 1.0
    wrong = gs.BrdfTable(table.values * 1.001)
    off = run(renderer, "data_out[i] = vec4(brdf_lookup(a.xyz), 0.0)", pack(angles), wrong)
    assert np.abs(off[:, :3] - cpu).max() > 1e-3    # the texture is what is read


def test_tabulated_brdf(renderer):
    rng = np.random.default_rng(23)
    table = smooth_table()
    Nn, V = unit(rng, N), unit(rng, N)
    L = unit(rng, N)
    gpu = run(renderer, "data_out[i] = vec4(tabulated_brdf(a.xyz, b.xyz, c.xyz), 0.0)",
              pack(Nn, L, V), table)[:, :3]
    cpu = lighting.tabulated_brdf(Nn, L, V, table.values)
    assert np.isfinite(gpu).all() and (cpu > 1.0).sum() > 100
    np.testing.assert_allclose(gpu, cpu, atol=2e-5 * 10, rtol=0)


def test_smith_g1(renderer):
    rng = np.random.default_rng(24)
    c = f32(np.concatenate([rng.uniform(-0.1, 1, N - 4), [0.0, 1.0, 1e-4, 0.9999999]]))
    m = f32(rng.choice([0.05, 0.3, 0.6, 1.5], N))
    gpu = run(renderer, "data_out[i] = vec4(smith_g1(a.x, a.y))", pack(np.stack([c, m], 1)))
    cpu = lighting.smith_g1(c, m)
    np.testing.assert_allclose(gpu[:, 0], cpu, atol=2e-6, rtol=0)


def test_cook_torrance_smith(renderer):
    rng = np.random.default_rng(25)
    Nn, V = unit(rng, N), unit(rng, N)
    mirror = 2 * np.sum(Nn * V, 1, keepdims=True) * Nn - V
    L = f32(mirror + 0.4 * rng.normal(size=(N, 3)))
    L = f32(L / np.linalg.norm(L, axis=1, keepdims=True))
    key = gs.VariantKey(shading="phong", specular_model="cook-torrance", fresnel="exact",
                        masking="smith")
    # roughness 0.4 in a.w and ior 1.5 in b.w: through the buffer, never literals
    inputs = pack(np.hstack([Nn, np.full((N, 1), 0.4)]), np.hstack([L, np.full((N, 1), 1.5)]), V)
    gpu = run(renderer, "data_out[i] = vec4(cook_torrance(a.xyz, b.xyz, c.xyz, a.w, b.w))",
              inputs, key=key)[:, 0]
    cpu = lighting.cook_torrance(Nn, L, V, 0.4, 1.5, "exact", "smith")
    vcav = lighting.cook_torrance(Nn, L, V, 0.4, 1.5, "exact")
    assert np.abs(cpu - vcav).max() > 0.05         # the variant is really a different G
    np.testing.assert_allclose(gpu, cpu, atol=2e-5, rtol=1e-4)

"""Each GLSL lighting twin evaluated on the GPU (a compute shader over float buffers) against
its NumPy twin on the same float32 inputs.  Inputs go through buffers, never literals, because
Mesa constant-folds literals with host math that differs from what it runs."""
import numpy as np
import pytest
from helpers import run_compute

import glshade as gs
from glshade import lighting
from glshade.gl.glsl import assemble
from glshade.gl.programs import LightBuffer, uniform_values, write_uniforms
from glshade.plan.lightset import material_terms, pack_lights
from glshade.plan.transforms import mesh_transform

COMPUTE = """#version 430
#include "lighting.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Inputs { vec4 data_in[]; };
layout(std430, binding = 1) writeonly buffer Outputs { vec4 data_out[]; };
uniform int u_count;
void main() {
    int i = int(gl_GlobalInvocationID.x);
    if (i >= u_count) return;
    vec4 a = data_in[4 * i], b = data_in[4 * i + 1], c = data_in[4 * i + 2], d = data_in[4 * i + 3];
    BODY;
}
"""


def run_twin(renderer, body, inputs, key=None, uniforms=None, lights=None):
    """Evaluate ``body`` (GLSL assigning data_out[i]) for each row of inputs (n, 4, 4)."""
    with renderer.ctx as ctx:
        return _run(ctx, body, inputs, key, uniforms, lights)


def _run(ctx, body, inputs, key, uniforms, lights):
    key = key or gs.VariantKey(shading="phong")
    src = assemble(COMPUTE.replace("BODY", body), key.prelude())
    prog = ctx.compute_shader(src)
    if uniforms:
        write_uniforms(prog, uniforms)
    light_buffer = LightBuffer(ctx)
    if lights is not None:
        prog["Lights"].binding = 0
        light_buffer.bind(lights)
    out = run_compute(ctx, prog, inputs)
    for obj in (prog, light_buffer):
        obj.release()
    return out


def unit(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def pack(*columns):
    """Rows of 4 vec4: each column is (n, k<=4) placed into slot a, b, c, d in order."""
    n = len(columns[0])
    out = np.zeros((n, 4, 4), np.float32)
    for slot, col in enumerate(columns):
        col = np.asarray(col, np.float32).reshape(n, -1)
        out[:, slot, :col.shape[1]] = col
    return out


def f32(x):
    return np.asarray(x, np.float32).astype(np.float64)


N = 4096


def test_safe_normalize(renderer):
    rng = np.random.default_rng(1)
    scale = 10.0 ** rng.uniform(-30, 30, (N, 1))
    v = f32(rng.normal(size=(N, 3)) * scale)
    v[:8] = 0.0                     # zero vectors
    v[8:16] *= 1e-25 / np.abs(v[8:16]).max(axis=1, keepdims=True)  # below the threshold
    gpu = run_twin(renderer, "data_out[i] = vec4(safe_normalize(a.xyz), 0.0)", pack(v))[:, :3]
    cpu = lighting.safe_normalize(v)
    assert np.isfinite(gpu).all()
    assert np.all(gpu[:16] == 0.0)
    np.testing.assert_allclose(gpu, cpu, atol=3e-7, rtol=0)


def test_attenuation(renderer):
    rng = np.random.default_rng(2)
    coeffs = f32(rng.uniform(0, 2, (N, 3)) ** 3)
    d = f32(rng.uniform(0, 50, N))
    gpu = run_twin(renderer, "data_out[i] = vec4(attenuation(a.xyz, b.x))", pack(coeffs, d))[:, 0]
    cpu = lighting.attenuation(coeffs, d)
    np.testing.assert_allclose(gpu, cpu, rtol=1e-6)


def test_spot_factor(renderer):
    rng = np.random.default_rng(3)
    L, D = f32(unit(rng, N)), f32(unit(rng, N))
    D[: N // 2] = f32(-L[: N // 2] + 0.3 * rng.normal(size=(N // 2, 3)))   # many inside
    D = f32(D / np.linalg.norm(D, axis=1, keepdims=True))
    cos_cut = f32(np.cos(np.radians(rng.uniform(0, 90, N))))
    exponent = f32(rng.choice([0.0, 1.0, 8.0, 64.0], N))
    gpu = run_twin(renderer, "data_out[i] = vec4(spot_factor(a.xyz, b.xyz, c.x, c.y))",
                   pack(L, D, np.stack([cos_cut, exponent], 1)))[:, 0]
    cpu = lighting.spot_factor(L, D, cos_cut, exponent)
    near_edge = np.abs(-np.sum(L * D, 1) - cos_cut) < 1e-6   # float32 may fall either side
    assert (cpu > 0).sum() > N // 4
    np.testing.assert_allclose(gpu[~near_edge], cpu[~near_edge], atol=2e-5 + 1e-7 * 64, rtol=0)


def test_diffuse(renderer):
    rng = np.random.default_rng(4)
    Nn, L = f32(unit(rng, N)), f32(unit(rng, N))
    gpu = run_twin(renderer, "data_out[i] = vec4(diffuse(a.xyz, b.xyz))", pack(Nn, L))[:, 0]
    np.testing.assert_allclose(gpu, lighting.diffuse(Nn, L), atol=2e-7, rtol=0)


@pytest.mark.parametrize("model", ["phong", "blinn"])
@pytest.mark.parametrize("ns", [0.0, 1.0, 8.0, 32.0, 128.0, 1024.0])
def test_specular(renderer, model, ns):
    rng = np.random.default_rng(5)
    Nn, V = f32(unit(rng, N)), f32(unit(rng, N))
    L = f32(unit(rng, N))
    # half the lights at the mirror direction (plus a small jitter) so highlights are sampled
    mirror = 2 * np.sum(Nn * V, 1, keepdims=True) * Nn - V
    L[: N // 2] = mirror[: N // 2] + 0.05 * rng.normal(size=(N // 2, 3))
    L = f32(L / np.linalg.norm(L, axis=1, keepdims=True))
    key = gs.VariantKey(shading="phong", specular_model=model, shininess_zero=ns == 0.0)
    gpu = run_twin(renderer, "data_out[i] = vec4(specular(a.xyz, b.xyz, c.xyz, d.x, d.y, d.z))",
                   pack(Nn, L, V, np.stack([np.full(N, ns), np.full(N, 0.3), np.full(N, 1.5)], 1)),
                   key=key)[:, 0]
    cpu = lighting.specular(Nn, L, V, ns, model)
    grazing = np.abs(np.sum(Nn * L, 1)) < 1e-6   # N.L sign may differ in float32
    assert (cpu[~grazing] > 0.5).sum() > 50, "highlights must be sampled"
    # pow(x, ns) on llvmpipe has relative error ~1.1e-7 * ns (docs/design.md, Measured on
    # llvmpipe), and the float32 rounding of x = R.V (about 1 ulp) adds as much again: measured
    # 2.25e-7 * ns at ns = 1024 on random inputs, so the per-term bound is 2e-5 + 2.5e-7 * ns.
    np.testing.assert_allclose(gpu[~grazing], cpu[~grazing], atol=2e-5 + 2.5e-7 * ns, rtol=0)


@pytest.mark.parametrize("model", ["phong", "blinn"])
def test_shade_with_all_light_types(renderer, model):
    import helpers

    scene = helpers.scene("ico1", "mixed16", model=model).replace(
        lights=helpers.light_set("mixed16") + helpers.light_set("spot"))
    mesh = scene.meshes[0]
    key = gs.variant_key(scene, mesh, "phong")
    assert key.n_point and key.n_directional and key.n_spot and key.attenuated and key.emissive
    rng = np.random.default_rng(6)
    P = f32(rng.uniform(-1, 1, (N, 3)) + [0, 0, -3])   # eye-relative points in front of the eye
    Nn = f32(unit(rng, N))
    V = f32(lighting.safe_normalize(-P))
    c = f32(rng.uniform(0, 1, (N, 3)))
    values = uniform_values(mesh_transform(mesh, scene.camera, 1.0),
                            material_terms(mesh.material, scene.ambient))
    lights = pack_lights(scene)
    gpu = run_twin(renderer,
                   "data_out[i] = vec4(shade(Surface(a.xyz, b.xyz, c.xyz, d.xyz, vec3(0.0))),"
                   " 0.0)",
                   pack(P, Nn, V, c), key=key, uniforms=values, lights=lights)[:, :3]
    terms = material_terms(mesh.material, scene.ambient)
    cpu = lighting.shade(lighting.Surface(P, Nn, V, c), terms, lights, key)
    assert np.isfinite(gpu).all()
    np.testing.assert_allclose(gpu, cpu, atol=2e-5 + 1e-7 * mesh.material.shininess, rtol=0)


def test_edge_values_through_buffers_give_no_nan(renderer):
    """Values on which llvmpipe returns NaN for the naive expressions (normalize(0),
    pow(negative, y), pow(0, 0)) come out finite and as the NumPy twin defines them."""
    zero = np.zeros((4, 3))
    Nn = np.array([[0, 0, 1.0]] * 4)
    L = np.array([[0, 0, 1.0], [0, 0, -1.0], [0, 1.0, 0], [0, 0, 1.0]])
    V = np.array([[0, 0, 1.0], [0, 0, 1.0], [0, 0, 1.0], [0, 0, 0.0]])
    gpu = run_twin(renderer, "data_out[i] = vec4(safe_normalize(a.xyz), "
                   "specular(b.xyz, c.xyz, d.xyz, 0.5, 0.3, 1.5))", pack(zero, Nn, L, V))
    assert np.isfinite(gpu).all()
    assert np.all(gpu[:, :3] == 0.0)
    np.testing.assert_allclose(gpu[:, 3], lighting.specular(Nn, L, V, 0.5), atol=1e-6)


# --- Cook-Torrance (specular_model="cook-torrance") ------------------------------------------

def ct_key(fresnel="exact", **kw):
    return gs.VariantKey(shading="phong", specular_model="cook-torrance", fresnel=fresnel, **kw)


def ct_tolerance(Nn, L, V, m, S):
    """Per-input bound on |S_gl - S_numpy| for Cook-Torrance on float32 inputs.

    Every cosine GL rounds (absolute ~2e-7 after a dot product) changes S by that much over the
    cosine it divides by (N.V in 1/(4 N.V); N.L and V.H in G), and the angle between N and H
    carries ~2e-7 rad of rounding (safe_normalize of L + V, the cross product), which moves
    the Beckmann exponent x = tan^2/m^2 by 2 sqrt(x) * 2e-7 / m.  Twice those coefficients,
    plus 2e-5 for exp, division and the Fresnel term, relative; 1e-6 absolute."""
    H = lighting.safe_normalize(L + V)
    nh = np.maximum(np.sum(Nn * H, 1), 0.0)
    x = np.sum(np.cross(Nn, H) ** 2, 1) / np.maximum(nh * nh, 1e-10) / m ** 2
    cos_min = np.minimum.reduce([np.maximum(np.sum(Nn * V, 1), 1e-4),
                                 np.where(np.sum(Nn * L, 1) > 0, np.sum(Nn * L, 1), 1.0),
                                 np.maximum(np.sum(V * H, 1), 1e-6)])
    rtol = 2e-5 + 4e-7 / cos_min + 8e-7 * np.sqrt(np.minimum(x, 1e4)) / m
    return 1e-6 + rtol * np.abs(S)


def lobe_inputs(rng, m, n=N):
    """Unit N, V at random; half of the L near the mirror direction of V (within a few m)."""
    Nn, V = f32(unit(rng, n)), f32(unit(rng, n))
    mirror = 2 * np.sum(Nn * V, 1, keepdims=True) * Nn - V
    L = unit(rng, n)
    spread = m * np.where(rng.uniform(size=(n // 2, 1)) < 0.5, 1.0, 3.0)
    L[: n // 2] = mirror[: n // 2] + spread * rng.normal(size=(n // 2, 3))
    return Nn, f32(L / np.linalg.norm(L, axis=1, keepdims=True)), V


CT_BODY = "data_out[i] = vec4(cook_torrance(a.xyz, b.xyz, c.xyz, d.x, d.y), " \
          "specular(a.xyz, b.xyz, c.xyz, d.z, d.x, d.y), 0.0, 0.0)"


@pytest.mark.parametrize("fresnel", ["exact", "schlick"])
@pytest.mark.parametrize("m", [1e-3, 0.05, 0.1, 0.3, 0.6, 1.0])
def test_cook_torrance(renderer, m, fresnel):
    rng = np.random.default_rng(int(1e4 * m) + len(fresnel))
    Nn, L, V = lobe_inputs(rng, m)
    ior = f32(rng.uniform(1.01, 3.0, N))
    ns = np.zeros(N)                # ns = 0 must not switch Cook-Torrance to S = 1
    gpu = run_twin(renderer, CT_BODY, pack(Nn, L, V, np.stack([np.full(N, m), ior, ns], 1)),
                   key=ct_key(fresnel, shininess_zero=True))
    cpu = lighting.cook_torrance(Nn, L, V, f32(m), ior, fresnel)
    assert np.isfinite(gpu).all()
    assert (cpu > 0.1 / m ** 2 * 0.04).sum() > 50, "the lobe's peak must be sampled"
    bound = ct_tolerance(Nn, L, V, f32(m), cpu)
    assert np.all(np.abs(gpu[:, 0] - cpu) <= bound), np.max(np.abs(gpu[:, 0] - cpu) / bound)
    spec = lighting.specular(Nn, L, V, 0.0, "cook-torrance", f32(m), ior, fresnel)
    lit = np.sum(Nn * L, 1) > 1e-6
    np.testing.assert_array_equal(spec[~lit & (np.sum(Nn * L, 1) <= 0)], 0.0)
    assert np.all(np.abs(gpu[lit, 1] - spec[lit]) <= bound[lit])


@pytest.mark.parametrize("fresnel", ["exact", "schlick"])
def test_fresnel_reflectance(renderer, fresnel):
    rng = np.random.default_rng(8)
    c = f32(rng.uniform(-0.2, 1.2, N))
    ior = f32(np.concatenate([rng.uniform(1.0001, 1.01, N // 4), rng.uniform(1.01, 5, N // 2),
                              rng.uniform(5, 100, N - N // 4 - N // 2)]))
    gpu = run_twin(renderer, "data_out[i] = vec4(fresnel_reflectance(a.x, a.y))",
                   pack(np.stack([c, ior], 1)), key=ct_key(fresnel))[:, 0]
    cpu = lighting.fresnel_reflectance(c, ior, fresnel)
    np.testing.assert_allclose(gpu, cpu, atol=3e-7, rtol=2e-6)


def test_cook_torrance_small_roughness_concentrates_at_the_mirror(renderer):
    """m = 0.02: the lobe peaks at the mirror direction with S = F(N.V) / (4 m^2 N.V) (H = N,
    G = 1) and has fallen below 1e-6 of that 6 m away."""
    m, theta_v = 0.02, np.radians(30.0)
    V = np.array([np.sin(theta_v), 0.0, np.cos(theta_v)])
    angles = np.radians(np.linspace(-6.0, 6.0, 1201))           # L in the plane of incidence
    L = np.stack([-np.sin(theta_v + angles), np.zeros_like(angles), np.cos(theta_v + angles)], 1)
    n = len(L)
    Nn = np.tile([0.0, 0.0, 1.0], (n, 1))
    gpu = run_twin(renderer, "data_out[i] = vec4(cook_torrance(a.xyz, b.xyz, c.xyz, d.x, d.y))",
                   pack(Nn, L, np.tile(V, (n, 1)), np.tile([m, 1.5], (n, 1))), key=ct_key())[:, 0]
    peak = lighting.fresnel_reflectance(np.cos(theta_v), 1.5) / (4 * m * m * np.cos(theta_v))
    assert abs(np.degrees(angles[np.argmax(gpu)])) <= 0.01
    np.testing.assert_allclose(gpu.max(), peak, rtol=1e-5)
    half_angle = np.abs(angles) / 2                               # the N-H angle
    assert np.all(gpu[np.tan(half_angle) > 6 * m] < 1e-6 * peak)


def test_cook_torrance_degenerate_inputs_are_finite(renderer):
    """L = -V (no half vector) gives 0; N.V -> 0 and below stays finite, continuous and under
    culling.specular_peak; N.L <= 0 gives 0 -- through buffers, never literals."""
    from glshade.plan.culling import specular_peak

    z = [0.0, 0.0, 1.0]
    eps = np.array([1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 0.0, -1e-5, -1e-3])
    V_graze = np.stack([np.sqrt(1 - eps ** 2), 0 * eps, eps], 1)   # N.V = eps
    L_graze = V_graze * [-1, 1, 1]                                  # the mirror direction
    V = np.vstack([[0.6, 0.0, 0.8], [0.6, 0.0, -0.8], [1.0, 0, 0], z, V_graze])
    L = np.vstack([[-0.6, 0.0, -0.8], [-0.6, 0.0, 0.8], [-1.0, 0, 0], [0, 0, -1.0], L_graze])
    n = len(V)
    Nn = np.tile(z, (n, 1))
    for m in (1e-3, 0.3):
        gpu = run_twin(renderer, CT_BODY, pack(Nn, L, V, np.tile([m, 1.5, 0.0], (n, 1))),
                       key=ct_key())
        cpu = lighting.cook_torrance(Nn, f32(L), f32(V), f32(m), 1.5)
        assert np.isfinite(gpu).all() and np.isfinite(cpu).all()
        np.testing.assert_array_equal(gpu[:4, :2], 0.0)          # L = -V, or N.L <= 0
        assert np.all(gpu[4:, 0] <= specular_peak(gs.Material(roughness=m), "cook-torrance"))
        np.testing.assert_allclose(gpu[4:, 0], cpu[4:], rtol=2e-5)
        # at grazing mirror incidence S = F / (4 m^2 max(N.V, 1e-4)): F -> 1 as N.V -> 0
        expect = lighting.fresnel_reflectance(np.maximum(eps, 1e-6), 1.5) / \
            (4 * m * m * np.maximum(eps, 1e-4))
        np.testing.assert_allclose(cpu[4:][eps > 0], expect[eps > 0], rtol=1e-6)


# --- lights with a range ---------------------------------------------------------------------

def test_range_window(renderer):
    """range_window over d from 0 to 2r, with d = r exactly and r = inf (no range) included."""
    rng = np.random.default_rng(9)
    r = f32(10.0 ** rng.uniform(-6, 6, N))
    d = f32(r * rng.uniform(0, 2, N))
    d[:64] = r[:64]                                   # d = r: exactly 0
    r[64:128] = np.inf                                # no range: exactly 1
    gpu = run_twin(renderer, "data_out[i] = vec4(range_window(a.x, a.y))",
                   pack(np.stack([d, r], 1)))[:, 0]
    cpu = lighting.range_window(d, r)
    assert np.all(gpu[:64] == 0.0) and np.all(gpu[64:128] == 1.0)
    assert np.all(gpu[d >= r] == 0.0) and (d >= r).sum() > N // 3
    # float32 d/r carries ~1 ulp; the window's slope is at most 8 x^3 (1 - x^4) <= 3.3 in x
    np.testing.assert_allclose(gpu, cpu, atol=1e-6, rtol=0)


@pytest.mark.parametrize("attenuated", [False, True])
def test_falloff(renderer, attenuated):
    rng = np.random.default_rng(10)
    coeffs = f32(rng.uniform(0, 0.1, (N, 3)) + [1, 0, 0])
    Lv = f32(rng.normal(size=(N, 3)) * 3)
    r = f32(rng.uniform(0.5, 8, N))
    r[::5] = np.inf
    key = gs.VariantKey(shading="phong", attenuated=attenuated, ranged=True)
    gpu = run_twin(renderer, "data_out[i] = vec4(falloff(a.xyz, b.x, c.xyz))",
                   pack(coeffs, r, Lv), key=key)[:, 0]
    cpu = lighting.falloff(coeffs, r, Lv, attenuated, True)
    d = np.linalg.norm(Lv, axis=1)
    assert np.all(gpu[d > r * (1 + 1e-6)] == 0.0) and (cpu > 0.3).sum() > 100
    np.testing.assert_allclose(gpu, cpu, atol=2e-6, rtol=1e-5)


@pytest.mark.parametrize("model", ["phong", "blinn"])
def test_shade_with_ranged_lights(renderer, model):
    """shade() with ranged and unranged point and spot lights whose range spheres cut
    through the sampled points."""
    import helpers

    scene = helpers.scene("ico1", "mixed16", model=model)
    lights = [x if isinstance(x, gs.DirectionalLight) else
              type(x)(**{**x.__dict__, "range": 3.0 + i % 3 if i % 4 else None})
              for i, x in enumerate(scene.lights)]
    scene = scene.replace(lights=lights)
    mesh = scene.meshes[0]
    key = gs.variant_key(scene, mesh, "phong")
    assert key.ranged and key.attenuated and key.n_point and key.n_spot
    rng = np.random.default_rng(11)
    P = f32(rng.uniform(-2, 2, (N, 3)) + [0, 0, -3])
    Nn = f32(unit(rng, N))
    V = f32(lighting.safe_normalize(-P))
    c = f32(rng.uniform(0, 1, (N, 3)))
    values = uniform_values(mesh_transform(mesh, scene.camera, 1.0),
                            material_terms(mesh.material, scene.ambient))
    lights = pack_lights(scene)
    gpu = run_twin(renderer,
                   "data_out[i] = vec4(shade(Surface(a.xyz, b.xyz, c.xyz, d.xyz, vec3(0.0))),"
                   " 0.0)",
                   pack(P, Nn, V, c), key=key, uniforms=values, lights=lights)[:, :3]
    terms = material_terms(mesh.material, scene.ambient)
    cpu = lighting.shade(lighting.Surface(P, Nn, V, c), terms, lights, key)
    unranged = lighting.shade(lighting.Surface(P, Nn, V, c), terms, lights,
                              gs.VariantKey(**{**key.__dict__, "ranged": False}))
    assert np.abs(cpu - unranged).max() > 0.01, "the ranges must change the result"
    np.testing.assert_allclose(gpu, cpu, atol=2e-5 + 1e-7 * mesh.material.shininess, rtol=0)


# --- texture-map twins: textured_color, perturbed_normal, shade_parts ----------------------
def test_textured_color(renderer):
    rng = np.random.default_rng(7)
    base, added, td, ts = (f32(rng.uniform(0, 2, (N, 3))) for _ in range(4))
    key = gs.VariantKey(shading="gouraud", diffuse_map=True)
    material = gs.Material(emissive=(0.2, 0.1, 0.05),
                           diffuse_map=gs.Texture(np.zeros((1, 1, 3), np.uint8)))
    terms = material_terms(material, (0.1, 0.1, 0.1))
    ke = terms.ke
    te = f32(rng.uniform(0, 1, (N, 3)))
    body = ("data_out[i] = vec4(textured_color(a.xyz, b.xyz, u_ke, c.xyz, d.xyz, "
            "vec3(a.w, b.w, c.w)), 0.0)")
    inputs = pack(np.c_[base, te[:, 0]], np.c_[added, te[:, 1]], np.c_[td, te[:, 2]], ts)
    uniforms = {"u_ke": np.asarray(ke, np.float32)}
    gpu = run_twin(renderer, body, inputs, key=key, uniforms=uniforms)[:, :3]
    cpu = lighting.textured_color(base, added, f32(ke), td, ts, te)
    assert np.allclose(gpu, cpu, rtol=1e-6, atol=1e-6)


def test_perturbed_normal(renderer):
    rng = np.random.default_rng(8)
    n = unit(rng, N)
    t = unit(rng, N)
    t = f32(t - np.sum(t * n, 1, keepdims=True) * n)
    sign = np.where(rng.uniform(size=N) < 0.5, -1.0, 1.0)
    texel = f32(rng.uniform(0, 1, (N, 3)))
    key = gs.VariantKey(shading="phong", normal_map=True)
    body = "data_out[i] = vec4(perturbed_normal(a.xyz, b, c.xyz), 0.0)"
    gpu = run_twin(renderer, body, pack(f32(n), np.c_[t, sign], texel), key=key)[:, :3]
    cpu = lighting.perturbed_normal(f32(n), np.c_[t, sign], texel)
    assert np.allclose(gpu, cpu, atol=2e-6)
    flat = lighting.perturbed_normal(f32(n), np.c_[t, sign], np.full((N, 3), [0.5, 0.5, 1.0]))
    assert np.allclose(flat, f32(n), atol=1e-6)      # (0.5, 0.5, 1) is the unperturbed normal


def test_shade_parts_split_the_specular_and_emission_off(renderer):
    rng = np.random.default_rng(9)
    material = gs.Material(emissive=0.1, specular=0.5, shininess=16.0,
                           diffuse_map=gs.Texture(np.zeros((1, 1, 3), np.uint8)))
    scene = gs.Scene(meshes=[gs.icosphere(1)], lights=[gs.PointLight(position=(1, 2, 3))],
                     camera=gs.Camera(eye=(0, 0, 4)))
    key = gs.variant_key(scene, scene.meshes[0].with_material(material), "gouraud")
    assert key.split_lighting and key.specular and key.emissive
    p = f32(rng.uniform(-1, 1, (N, 3)))
    n = f32(unit(rng, N))
    v = f32(lighting.safe_normalize(-p + [0, 0, 4.0]))
    c = f32(rng.uniform(0, 1, (N, 3)))
    terms = material_terms(material, scene.ambient)
    tr = mesh_transform(scene.meshes[0], scene.camera, 1.0)
    uniforms = uniform_values(tr, terms)
    lights = pack_lights(scene, scene.lights)
    body = ("vec3 base, added; shade_parts(Surface(a.xyz, b.xyz, c.xyz, d.xyz, vec3(0.0)), "
            "base, added); data_out[i] = vec4(base, added.x)")
    gpu = run_twin(renderer, body, pack(p, n, v, c), key=key, uniforms=uniforms, lights=lights)
    base, added = lighting.shade_parts(lighting.Surface(p, n, v, c), terms, lights, key)
    assert np.allclose(gpu[:, :3], base, rtol=1e-4, atol=1e-5)
    assert np.allclose(gpu[:, 3], added[:, 0], rtol=1e-4, atol=1e-5)
    assert np.all(added >= terms.ke - 1e-12) and np.any(added > terms.ke + 1e-3)

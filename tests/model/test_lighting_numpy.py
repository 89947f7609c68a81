"""Analytic checks of the float64 NumPy lighting twins in glshade.lighting (no GL).

Inputs are built the way the reference backend builds them: lightset.material_terms /
pack_lights (eye-relative positions) and variant.variant_key.
"""
import dataclasses
import math

import numpy as np
import pytest

import glshade as gs
from glshade import lighting as lt
from glshade.plan.lightset import material_terms, pack_lights
from glshade.plan.variant import variant_key

TRI = gs.Mesh(np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]), [[0, 1, 2]],
              normals=np.tile([0.0, 0, 1], (3, 1)))


def unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def setup(material, lights, *, ambient=0.0, eye=(0.0, 0.0, 0.0), specular_model="phong",
          shading="phong"):
    """(MaterialTerms, LightSet, VariantKey, eye) for one mesh with ``material``."""
    eye = tuple(float(x) for x in eye)
    camera = gs.Camera(eye=eye, target=(eye[0], eye[1], eye[2] - 1.0))
    mesh = dataclasses.replace(TRI, material=material)
    scene = gs.Scene(meshes=[mesh], lights=lights, camera=camera, ambient=ambient,
                     specular_model=specular_model)
    return (material_terms(material, scene.ambient), pack_lights(scene),
            variant_key(scene, mesh, shading), np.asarray(eye))


def no_nan_or_inf(*arrays):
    for a in arrays:
        assert np.all(np.isfinite(a)), a


# --------------------------------------------------------------------------- safe_normalize

def test_safe_normalize_zero_and_tiny_give_zero():
    with np.errstate(all="raise"):
        out = lt.safe_normalize(np.array([[0.0, 0, 0], [1e-25, 0, 0], [1e-25, -1e-25, 1e-21],
                                          [-0.0, 0.0, -0.0]]))
    assert out.tolist() == [[0, 0, 0]] * 4


@pytest.mark.parametrize("v", [[1e30, 0, 0], [1e30, -1e30, 1e30], [1e300, 1e300, 0],
                               [3.0, 4.0, 0.0], [1e-19, 0, 0], [2e-20, 2e-20, -2e-20],
                               [1e308, -1e308, 1e308], [5e-324, 0, 1e-20]])
def test_safe_normalize_gives_unit_vectors_without_overflow(v):
    with np.errstate(over="raise", invalid="raise", divide="raise"):  # underflow is fine
        u = lt.safe_normalize(np.array(v))
    no_nan_or_inf(u)
    assert np.linalg.norm(u) == pytest.approx(1.0, abs=1e-15)
    # parallel to v, same sign per component
    assert np.all(np.sign(u) == np.sign(v))
    exact = np.array(v, dtype=np.float64) / max(abs(x) for x in v)
    np.testing.assert_allclose(u, exact / np.linalg.norm(exact), rtol=1e-15, atol=1e-300)


def test_safe_normalize_broadcasts_over_leading_axes():
    rng = np.random.default_rng(0)
    v = rng.normal(size=(4, 5, 3)) * 10.0 ** rng.integers(-15, 30, size=(4, 5, 1))
    v[1, 2] = 0.0
    with np.errstate(over="raise", invalid="raise", divide="raise"):
        u = lt.safe_normalize(v)
    assert u.shape == (4, 5, 3)
    no_nan_or_inf(u)
    n = np.linalg.norm(u, axis=-1)
    assert n[1, 2] == 0.0
    n[1, 2] = 1.0
    np.testing.assert_allclose(n, 1.0, atol=1e-15)


def test_safe_normalize_is_bit_identical_to_the_reduction_formula():
    """The per-component form (for speed) gives the bits of max(|v|) and sum(u * u)."""
    rng = np.random.default_rng(3)
    v = rng.normal(size=(20000, 3)) * 10.0 ** rng.uniform(-40, 40, size=(20000, 1))
    v[:50] = 0.0
    v[50:100, 1:] = 0.0
    v[100:150] *= 1e-22
    m = np.max(np.abs(v), axis=-1, keepdims=True)
    ok = m >= lt.SAFE_NORMALIZE_EPS
    u = v * (1.0 / np.where(ok, m, 1.0))
    plain = np.where(ok, u / np.sqrt(np.maximum(np.sum(u * u, axis=-1)[..., None], 1.0)), 0.0)
    got = lt.safe_normalize(v)
    assert got.tobytes() == plain.tobytes()
    assert lt.safe_normalize(v[7]).tobytes() == plain[7].tobytes()  # one vector


# --------------------------------------------------------------------------- attenuation

def test_attenuation_formula():
    d = np.linspace(0.0, 50.0, 101)
    for coeffs in [(1, 0, 0), (0, 0, 1), (1, 0.5, 0.25), (0.2, 1.5, 0.0)]:
        a, b, c = coeffs
        with np.errstate(divide="ignore"):
            expected = 1.0 / (a + b * d + c * d * d)
            got = lt.attenuation(np.array(coeffs, float), d)
        mask = np.isfinite(expected)
        np.testing.assert_allclose(got[mask], expected[mask], rtol=1e-15)


def test_attenuation_at_zero_distance_inverse_square_is_finite():
    with np.errstate(all="raise"):
        v = lt.attenuation(np.array([0.0, 0.0, 1.0]), np.array([0.0]))
    no_nan_or_inf(v)
    assert v[0] > 1e19


def test_point_light_inverse_square_over_a_plane():
    # Light at height h above the plane z = 0 (normal +z): irradiance = cos(theta) / d^2
    # = h / d^3, times kd * Il.  Camera (eye) far from the origin: positions are eye-relative.
    h, Il, kd = 2.5, 3.0, 0.8
    light_pos = np.array([0.7, -0.4, h])
    mat = gs.Material(emissive=0, ambient=0, diffuse=kd, specular=0, shininess=10)
    terms, lights, key, eye = setup(mat, [gs.PointLight(position=tuple(light_pos), intensity=Il,
                                                        attenuation=(0, 0, 1))],
                                    eye=(3.0, 4.0, 20.0))
    assert key.attenuated and key.n_point == 1 and not key.specular
    x, y = np.meshgrid(np.linspace(-6, 6, 41), np.linspace(-5, 7, 37))
    P = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], axis=1)
    N = np.tile([0.0, 0.0, 1.0], (len(P), 1))
    V = unit(eye - P)
    out = lt.shade(lt.Surface(P - eye, N, V, np.ones_like(P)), terms, lights, key)
    d = np.linalg.norm(light_pos - P, axis=1)
    expected = kd * Il * h / d ** 3
    np.testing.assert_allclose(out, np.repeat(expected[:, None], 3, axis=1), rtol=1e-12)
    # falloff: doubling the distance straight below the light quarters the irradiance
    below = np.array([[0.7, -0.4, 0.0], [0.7, -0.4, -h]])
    up = np.tile([0.0, 0, 1], (2, 1))
    out2 = lt.shade(lt.Surface(below - eye, up, up, np.ones((2, 3))), terms, lights, key)
    assert out2[0, 0] / out2[1, 0] == pytest.approx(4.0, rel=1e-13)


# --------------------------------------------------------------------------- spot

def cone_L(angle_deg, D):
    """A unit L (surface -> light) whose ray light -> surface makes ``angle_deg`` with the
    cone axis D, i.e. -L.D = cos(angle)."""
    D = unit(D)
    perp = unit(np.cross(D, [0.3, 1.0, 0.2]))
    a = math.radians(angle_deg)
    ray = math.cos(a) * D + math.sin(a) * perp   # direction light -> surface
    return -ray


@pytest.mark.parametrize("cutoff", [5.0, 25.0, 60.0, 89.0])
@pytest.mark.parametrize("exponent", [0.0, 1.0, 8.0, 37.5])
def test_spot_factor_inside_and_outside_the_cone(cutoff, exponent):
    D = unit([0.2, -0.3, -1.0])
    cos_cut = math.cos(math.radians(cutoff))
    eps = 1e-6
    L = np.array([cone_L(cutoff - eps, D), cone_L(cutoff + eps, D), cone_L(0.0, D),
                  cone_L(cutoff / 2, D), cone_L(cutoff + 5, D), cone_L(179.0, D)])
    got = lt.spot_factor(L, D, cos_cut, exponent)
    cos_in = [math.cos(math.radians(a)) for a in (cutoff - eps, 0.0, cutoff / 2)]
    expected_in = [1.0 if exponent == 0 else c ** exponent for c in cos_in]
    assert got[[0, 2, 3]] == pytest.approx(expected_in, rel=1e-9)
    assert got[1] == 0.0 and got[4] == 0.0 and got[5] == 0.0
    if exponent == 0:
        assert got[0] == got[2] == got[3] == 1.0


def test_spot_factor_exponent_per_point_and_behind_the_light():
    D = np.array([0.0, 0.0, -1.0])
    L = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [0.0, 0.0, 1.0]])  # under / above / under
    got = lt.spot_factor(L, D, math.cos(math.radians(90.0)), np.array([0.0, 0.0, 5.0]))
    assert got.tolist() == [1.0, 0.0, 1.0]
    with np.errstate(all="raise"):
        wide = lt.spot_factor(L, D, -1.0, np.array([3.0, 3.0, 0.0]))
    no_nan_or_inf(wide)
    assert wide.tolist() == [1.0, 0.0, 1.0]   # max(-L.D, 0)^e clamps the base


# --------------------------------------------------------------------------- specular

N_UP = np.array([0.0, 0.0, 1.0])


def mirror(L, N):
    return 2.0 * np.dot(N, L) * N - L


@pytest.mark.parametrize("ns", [1.0, 8.0, 64.0, 1000.0])
def test_phong_specular_peaks_at_the_mirror_direction(ns):
    L = unit([1.0, 0.3, 2.0])
    R = mirror(L, N_UP)
    s = lt.specular(N_UP, L, R, ns, "phong")
    assert s == pytest.approx(1.0, abs=1e-13)
    # a fan of view directions around R: all strictly lower, S = cos(angle)^ns
    angles = np.radians([0.5, 2, 10, 30, 60])
    axis = unit(np.cross(R, [0.0, 1.0, 0.0]))
    Vs = np.array([math.cos(a) * R + math.sin(a) * np.cross(axis, R) for a in angles])
    got = lt.specular(np.tile(N_UP, (len(Vs), 1)), np.tile(L, (len(Vs), 1)), Vs, ns, "phong")
    assert np.all(got < s)
    np.testing.assert_allclose(got, np.cos(angles) ** ns, rtol=1e-9)


@pytest.mark.parametrize("ns", [1.0, 8.0, 64.0, 1000.0])
def test_blinn_specular_peaks_where_N_equals_H(ns):
    rng = np.random.default_rng(int(ns))
    L = unit(rng.normal(size=(50, 3)))
    V = unit(rng.normal(size=(50, 3)))
    keep = np.einsum("ij,ij->i", L, V) > -0.9
    L, V = L[keep], V[keep]
    N = unit(L + V)                            # N == H
    s = lt.specular(N, L, V, ns, "blinn")
    np.testing.assert_allclose(s, 1.0, atol=1e-13)
    # tilt N away from H: lower, and equal to (N.H)^ns
    Nt = unit(N + 0.2 * unit(np.cross(N, [0.1, 0.7, 0.3])))
    nl = np.einsum("ij,ij->i", Nt, L)
    st = lt.specular(Nt, L, V, ns, "blinn")
    nh = np.einsum("ij,ij->i", Nt, unit(L + V))
    np.testing.assert_allclose(st, np.where(nl > 0, np.maximum(nh, 0) ** ns, 0.0), rtol=1e-12)
    assert np.all(st[nl > 0] < 1.0)


def test_blinn_at_mirror_direction_is_one():
    L = unit([1.0, 0.0, 1.0])
    V = unit([-1.0, 0.0, 1.0])                 # the mirror of L about +z: H = +z exactly
    assert lt.specular(N_UP, L, V, 50.0, "blinn") == 1.0


@pytest.mark.parametrize("model", ["phong", "blinn"])
@pytest.mark.parametrize("ns", [0.0, 1.0, 32.0])
def test_specular_zero_when_light_is_behind_even_at_the_mirror(model, ns):
    Ls = unit(np.array([[0.6, 0.0, -0.8], [1.0, 0.0, -0.01], [0.0, 0.3, -1.0],
                        [1.0, 0.0, 0.0]]))    # last one grazing: N.L == 0
    for L in Ls:
        R = mirror(L, N_UP)                    # camera at the mirror direction: R.V = 1
        for V in (unit(R) if np.linalg.norm(R) > 0 else N_UP, N_UP, unit([-1.0, 0.0, 0.2])):
            with np.errstate(all="raise"):
                s = lt.specular(N_UP, L, V, ns, model)
            assert s == 0.0, (L, V, s)


def test_blinn_guard_matters():
    # With the light just below the horizon, N.H is still positive: only the N.L guard zeroes S.
    L = unit([1.0, 0.0, -0.01])
    V = N_UP
    assert np.dot(N_UP, unit(L + V)) > 0.5
    assert lt.specular(N_UP, L, V, 4.0, "blinn") == 0.0


@pytest.mark.parametrize("model", ["phong", "blinn"])
def test_shininess_zero_gives_one_where_lit(model):
    L = unit(np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.1], [0.3, 0.4, 0.5], [1.0, 0.0, -0.1],
                       [0.0, 1.0, 0.0]]))
    V = unit(np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.1], [-0.3, -0.4, -0.5], [-1.0, 0, 0.1],
                       [0.0, 0.0, 1.0]]))      # includes R.V < 0 and N.H < 0 cases
    N = np.tile(N_UP, (len(L), 1))
    with np.errstate(all="raise"):
        s = lt.specular(N, L, V, 0.0, model)
    assert s.tolist() == [1.0, 1.0, 1.0, 0.0, 0.0]


def test_specular_pow_base_is_clamped():
    # R.V < 0 with a fractional exponent would be NaN without the clamp
    L = unit([1.0, 0.0, 1.0])
    V = unit([1.0, 0.0, 0.2])                  # away from the mirror: R.V < 0
    assert np.dot(mirror(L, N_UP), V) < 0
    with np.errstate(all="raise"):
        assert lt.specular(N_UP, L, V, 2.5, "phong") == 0.0


def test_diffuse_is_clamped_lambert():
    L = unit(np.array([[0, 0, 1.0], [1, 0, 1.0], [1, 0, 0.0], [0, 0, -1.0]]))
    np.testing.assert_allclose(lt.diffuse(np.tile(N_UP, (4, 1)), L),
                               [1.0, math.sqrt(0.5), 0.0, 0.0], atol=1e-15)


# --------------------------------------------------------------------------- shade()

def reference_shade(Pw, N, V, c, mat, Ia, lights, model):
    """I = ke + ka*c*Ia + sum att*spot*Il*(kd*c*max(N.L,0) + ks*S), one point, world space,
    written out directly from the equation in docs/design.md."""
    ke, ka, kd, ks = (np.array(x) for x in (mat.emissive, mat.ambient, mat.diffuse,
                                             mat.specular))
    out = ke + ka * c * np.array(Ia)
    for light in lights:
        if isinstance(light, gs.DirectionalLight):
            L = -np.array(light.direction)
            att, spot = 1.0, 1.0
        else:
            Lv = np.array(light.position) - Pw
            d = math.sqrt(Lv @ Lv)
            L = Lv / d
            a, b, cc = light.attenuation
            att = 1.0 / (a + b * d + cc * d * d)
            spot = 1.0
            if isinstance(light, gs.SpotLight):
                cos_a = -(L @ np.array(light.direction))
                cos_cut = math.cos(math.radians(light.cutoff))
                spot = (max(cos_a, 0.0) ** light.exponent if light.exponent else 1.0) \
                    if cos_a >= cos_cut else 0.0
        nl = N @ L
        if nl <= 0:
            S = 0.0
        elif mat.shininess == 0:
            S = 1.0
        elif model == "phong":
            R = 2 * nl * N - L
            S = max(R @ V, 0.0) ** mat.shininess
        else:
            H = (L + V) / math.sqrt((L + V) @ (L + V))
            S = max(N @ H, 0.0) ** mat.shininess
        out = out + att * spot * np.array(light.intensity) * (kd * c * max(nl, 0.0) + ks * S)
    return out


MIXED_LIGHTS = [
    gs.DirectionalLight(direction=(-0.3, -0.5, -1.0), intensity=(0.7, 0.6, 0.5)),
    gs.PointLight(position=(1.5, 2.0, 3.0), intensity=(1.0, 0.9, 0.8),
                  attenuation=(1.0, 0.1, 0.05)),
    gs.SpotLight(position=(0.0, 0.5, 4.0), direction=(0.0, -0.1, -1.0),
                 intensity=(1.5, 1.4, 1.2), attenuation=(0.5, 0.0, 0.02), cutoff=25.0,
                 exponent=3.0),
    gs.PointLight(position=(-2.0, -1.0, 1.0), intensity=(0.3, 0.4, 0.5),
                  attenuation=(0.0, 0.0, 1.0)),
]
MIXED_MATERIAL = gs.Material(emissive=(0.02, 0.01, 0.03), ambient=(0.1, 0.15, 0.2),
                             diffuse=(0.6, 0.5, 0.4), specular=(0.4, 0.35, 0.3), shininess=20.0)


def random_points(n, seed):
    rng = np.random.default_rng(seed)
    Pw = np.column_stack([rng.uniform(-1.5, 1.5, (n, 2)), rng.uniform(-0.5, 0.5, n)])
    N = unit(rng.normal(size=(n, 3)) + [0.0, 0.0, 1.2])
    c = rng.uniform(0.2, 1.0, (n, 3))
    return Pw, N, c


@pytest.mark.parametrize("model", ["phong", "blinn"])
@pytest.mark.parametrize("ns", [20.0, 0.0, 1.5])
def test_shade_equals_hand_written_formula(model, ns):
    mat = dataclasses.replace(MIXED_MATERIAL, shininess=ns)
    eye = (0.3, -0.2, 6.0)
    terms, lights, key, eye_a = setup(mat, MIXED_LIGHTS, ambient=(0.3, 0.25, 0.2), eye=eye,
                                      specular_model=model)
    assert (key.n_directional, key.n_point, key.n_spot) == (1, 2, 1)
    assert key.attenuated and key.specular and key.emissive
    Pw, N, c = random_points(400, seed=int(ns * 10) + len(model))
    V = unit(eye_a - Pw)
    with np.errstate(all="raise"):
        out = lt.shade(lt.Surface(Pw - eye_a, N, V, c), terms, lights, key)
    assert out.shape == (400, 3)
    no_nan_or_inf(out)
    expected = np.array([reference_shade(Pw[i], N[i], V[i], c[i], mat, (0.3, 0.25, 0.2),
                                         MIXED_LIGHTS, model) for i in range(len(Pw))])
    np.testing.assert_allclose(out, expected, rtol=1e-12, atol=1e-15)
    # the spot light must actually be inside its cone for some points and outside for others
    spot = MIXED_LIGHTS[2]
    cos_a = -unit(np.array(spot.position) - Pw) @ np.array(spot.direction)
    inside = cos_a >= spot.cos_cutoff
    assert 0 < inside.sum() < len(inside)


def test_shade_directional_only_simple_case():
    # One directional light straight down onto an upward normal, viewer at the mirror: every
    # term is 1 or 0, so I = ke + ka*c*Ia + Il*(kd*c + ks).
    mat = gs.Material(emissive=(0.01, 0.02, 0.03), ambient=(0.1, 0.2, 0.3),
                      diffuse=(0.4, 0.5, 0.6), specular=(0.7, 0.8, 0.9), shininess=7)
    terms, lights, key, eye = setup(mat, [gs.DirectionalLight(direction=(0, 0, -1),
                                                              intensity=(2.0, 1.0, 0.5))],
                                    ambient=(0.5, 0.5, 0.5))
    c = np.array([[1.0, 0.5, 0.25]])
    at = lt.Surface(np.array([[0.0, 0.0, -3.0]]), N_UP[None], N_UP[None], c)
    out = lt.shade(at, terms, lights, key)
    ke, ka, kd, ks = (np.array(x) for x in (mat.emissive, mat.ambient, mat.diffuse,
                                             mat.specular))
    expected = ke + ka * c[0] * 0.5 + np.array([2.0, 1.0, 0.5]) * (kd * c[0] + ks)
    np.testing.assert_allclose(out[0], expected, rtol=1e-15)


def test_shade_no_nan_for_degenerate_inputs():
    # zero normals, a point exactly at a light, zero view vector
    terms, lights, key, eye = setup(MIXED_MATERIAL, MIXED_LIGHTS, ambient=0.2)
    P = np.array([[1.5, 2.0, 3.0], [0.0, 0.5, 4.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]) - eye
    N = np.array([[0.0, 0, 0], [0.0, 0, 1], [0.0, 0, 0], [0.0, 0, 1]])
    V = np.array([[0.0, 0, 1], [0.0, 0, 0], [0.0, 0, 0], [0.0, 0, 1]])
    with np.errstate(divide="ignore"):   # inverse-square at d = 0 is clamped, not inf
        out = lt.shade(lt.Surface(P, N, V, np.ones((4, 3))), terms, lights, key)
    no_nan_or_inf(out)


# --------------------------------------------------------------------------- variant key

def test_variant_key_reflects_the_scene():
    mat = gs.Material(emissive=0, specular=0)
    _, _, key, _ = setup(mat, [gs.PointLight(attenuation=(1, 0, 0))])
    assert not key.attenuated and not key.specular and not key.emissive
    assert not key.shininess_zero and key.n_point == 1
    _, _, key, _ = setup(dataclasses.replace(MIXED_MATERIAL, shininess=0), MIXED_LIGHTS,
                         specular_model="blinn")
    assert key.attenuated and key.specular and key.emissive and key.shininess_zero
    assert key.specular_model == "blinn"
    _, _, key, _ = setup(MIXED_MATERIAL, [])
    assert not key.specular                    # no lights, no specular


def _inputs(seed=3):
    eye = (0.0, 0.0, 6.0)
    terms, lights, key, eye_a = setup(MIXED_MATERIAL, MIXED_LIGHTS, ambient=0.2, eye=eye)
    Pw, N, c = random_points(200, seed)
    V = unit(eye_a - Pw)
    return terms, lights, key, Pw - eye_a, N, V, c


def test_key_specular_false_drops_the_ks_term():
    terms, lights, key, P, N, V, c = _inputs()
    surf = lt.Surface(P, N, V, c)
    full = lt.shade(surf, terms, lights, key)
    no_spec = lt.shade(surf, terms, lights, dataclasses.replace(key, specular=False))
    no_ks = lt.shade(surf, dataclasses.replace(terms, ks=np.zeros(3)), lights, key)
    np.testing.assert_allclose(no_spec, no_ks, rtol=1e-14, atol=1e-16)
    assert np.abs(full - no_spec).max() > 1e-3   # the term mattered


def test_key_attenuated_false_ignores_attenuation():
    terms, lights, key, P, N, V, c = _inputs()
    surf = lt.Surface(P, N, V, c)
    assert key.attenuated
    full = lt.shade(surf, terms, lights, key)
    skipped = lt.shade(surf, terms, lights, dataclasses.replace(key, attenuated=False))
    ones = dataclasses.replace(lights, point_att=np.tile([1.0, 0, 0], (len(lights.point_att), 1)),
                               spot_att=np.tile([1.0, 0, 0], (len(lights.spot_att), 1)))
    unattenuated = lt.shade(surf, terms, ones, key)
    np.testing.assert_allclose(skipped, unattenuated, rtol=1e-14, atol=1e-16)
    assert np.abs(full - skipped).max() > 1e-3


def test_key_emissive_false_drops_ke():
    terms, lights, key, P, N, V, c = _inputs()
    surf = lt.Surface(P, N, V, c)
    full = lt.shade(surf, terms, lights, key)
    skipped = lt.shade(surf, terms, lights, dataclasses.replace(key, emissive=False))
    np.testing.assert_allclose(full - skipped, np.broadcast_to(terms.ke, full.shape),
                               rtol=1e-12, atol=1e-15)


def test_key_light_counts_bound_the_loops():
    terms, lights, key, P, N, V, c = _inputs()
    surf = lt.Surface(P, N, V, c)
    none = lt.shade(surf, terms, lights,
                    dataclasses.replace(key, n_directional=0, n_point=0, n_spot=0))
    np.testing.assert_allclose(none, terms.ke + terms.ka * c * terms.Ia, rtol=1e-15)
    # dropping the spot light equals a scene without it
    no_spot = dataclasses.replace(key, n_spot=0)
    scene_lights = [x for x in MIXED_LIGHTS if not isinstance(x, gs.SpotLight)]
    t2, l2, k2, _ = setup(MIXED_MATERIAL, scene_lights, ambient=0.2, eye=(0.0, 0.0, 6.0))
    np.testing.assert_allclose(lt.shade(surf, terms, lights, no_spot),
                               lt.shade(surf, t2, l2, k2), rtol=1e-14)


def test_specular_model_from_key_is_used():
    terms, lights, key, P, N, V, c = _inputs()
    surf = lt.Surface(P, N, V, c)
    phong = lt.shade(surf, terms, lights, key)
    blinn = lt.shade(surf, terms, lights, dataclasses.replace(key, specular_model="blinn"))
    assert np.abs(phong - blinn).max() > 1e-3


def test_pack_lights_is_eye_relative():
    eye = (1e6, -2e6, 3e6)
    _, lights, _, eye_a = setup(MIXED_MATERIAL, MIXED_LIGHTS, eye=eye)
    np.testing.assert_array_equal(lights.point_pos[0], np.array([1.5, 2.0, 3.0]) - eye_a)
    np.testing.assert_array_equal(lights.spot_pos[0], np.array([0.0, 0.5, 4.0]) - eye_a)
    np.testing.assert_allclose(lights.dir_L[0], -unit([-0.3, -0.5, -1.0]), rtol=1e-15)
    assert lights.spot_cos[0] == pytest.approx(math.cos(math.radians(25.0)), abs=1e-15)
    assert lights.spot_exp.tolist() == [3.0]


def test_the_surface_record_has_the_same_fields_in_both_twins():
    import re

    from glshade.gl.glsl import load_glsl

    body = re.search(r"struct Surface \{(.*?)\};", load_glsl("lighting.glsl"), re.S)
    assert body, "shaders/lighting.glsl has no struct Surface"
    glsl_fields = re.findall(r"vec3 (\w+);", body.group(1))
    assert tuple(glsl_fields) == lt.Surface._fields
    # the functions that take a surface take it first in both twins
    source = load_glsl("lighting.glsl")
    for name in ("shade", "light_term"):
        assert re.search(rf"vec3 {name}\(Surface s\b", source), name
    for name in ("point_light", "spot_light"):
        assert re.search(rf"vec3 {name}\(int i, Surface s\)", source), name

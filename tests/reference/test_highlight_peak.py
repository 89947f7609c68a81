"""The specular peak: a face (or fragment) whose mirror direction points exactly at the eye,
where S = x**ns has its largest slope ns.  GL's float32 base x comes out up to ~10 ulps below
float64's 1, so the float error there is ~ns * 10 * 2**-24: over the old bound
3e-5 + 1e-7 * ns at ns = 128 (a random property search found 6.8e-5), within
helpers.float_bound (docs/float-error.md)."""
import warnings

import numpy as np
import pytest
from helpers import float_bound

import glshade as gs

SIZE = (64, 64)


def peak_scene(rng, ns, model):
    """One triangle seen exactly in the mirror direction of a directional light at its
    centroid, pure specular."""
    n = rng.normal(size=3)
    n /= np.linalg.norm(n)
    t = np.cross(n, rng.normal(size=3))
    t /= np.linalg.norm(t)
    b = np.cross(n, t)
    c = rng.uniform(-0.3, 0.3, 3)
    tri = c + 0.9 * np.array([t, -0.5 * t - 0.87 * b, -0.5 * t + 0.87 * b])
    if np.dot(np.cross(tri[1] - tri[0], tri[2] - tri[0]), n) < 0:
        tri = tri[[0, 2, 1]]
    a = rng.normal(size=3)
    a -= np.dot(a, n) * n
    a /= np.linalg.norm(a)
    angle = rng.uniform(0.1, 1.2)
    to_eye = np.cos(angle) * n + np.sin(angle) * a
    to_light = np.cos(angle) * n - np.sin(angle) * a
    material = gs.Material(ambient=0, diffuse=0, emissive=0, specular=1, shininess=ns)
    camera = gs.Camera(eye=tuple(c + rng.uniform(2.5, 5) * to_eye), target=tuple(c),
                       up=tuple(t), fov_y=40, near=0.5, far=20)
    return gs.Scene(meshes=[gs.Mesh(tri, [[0, 1, 2]], material=material)],
                    lights=[gs.DirectionalLight(direction=tuple(-to_light), intensity=1.0)],
                    camera=camera, ambient=0.0, specular_model=model)


def peak_errors(renderer, ns, model, shading, count=12, seed=0):
    """Max |GL - reference| over the covered pixels of ``count`` peak scenes."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        scene = peak_scene(rng, ns, model)
        gl = renderer.render(scene, shading)
        ref = gs.render_reference(scene, shading, SIZE)
        both = gl.mask & ref.mask
        assert both.sum() > 50
        out.append(float(np.abs(gl.color.astype(np.float64) - ref.color)[both].max()))
    return np.array(out)


@pytest.fixture(scope="module")
def small(make_renderer):
    return make_renderer(SIZE)


@pytest.mark.parametrize("ns", [128.0, 1000.0])
@pytest.mark.parametrize("model", ["phong", "blinn"])
@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_the_highlight_peak_stays_within_the_float_bound(small, shading, model, ns):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gs.RenderWarning)
        errors = peak_errors(small, ns, model, shading)
    assert errors.max() <= float_bound(ns), (errors.max(), float_bound(ns))


def test_the_old_bound_is_broken_at_the_peak(small):
    """Negative control: the peak really is where float32 loses ns * ulps (so the test above
    tests something): flat, Phong model, ns = 128 exceeds 3e-5 + 1e-7 * ns."""
    errors = peak_errors(small, 128.0, "phong", "flat", count=40, seed=1)
    assert errors.max() > 3e-5 + 1e-7 * 128.0

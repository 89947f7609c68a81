"""Property-based: random meshes, materials, lights and cameras render on GL within the accuracy
section 6 targets of the reference, with no non-finite value anywhere.

A scene is drawn as a JSON-able dict (``params``) and built by :func:`build`.  When a case
fails, hypothesis shrinks it and the last (smallest) failing dict is written to
``tests/regressions/last-failure.json``; commit it under a new name to keep it: every file in
``tests/regressions/`` is replayed by :func:`test_saved_regressions`.
"""
import json
from pathlib import Path

import numpy as np
import pytest
from helpers import float_bound, rotation
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import glshade as gs

REGRESSIONS = Path(__file__).resolve().parents[1] / "regressions"
SIZE = (160, 160)

unit = st.floats(0.0, 1.0)
vec = st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)).filter(
    lambda v: np.linalg.norm(v) > 0.1)
light = st.fixed_dictionaries({
    "kind": st.sampled_from(["point", "directional", "spot"]),
    "position": st.tuples(st.floats(-3, 3), st.floats(-3, 3), st.floats(1.6, 4)),
    "direction": vec, "intensity": st.floats(0.0, 1.5),
    "attenuation": st.tuples(st.floats(0.2, 1), st.floats(0, 0.5), st.floats(0, 0.2)),
    "cutoff": st.floats(1.0, 89.0), "exponent": st.floats(0.0, 64.0)})
params_strategy = st.fixed_dictionaries({
    "mesh": st.sampled_from(["ico1", "ico2", "ico3", "soup", "torus"]),
    "seed": st.integers(0, 10_000),
    "scale": st.tuples(st.floats(0.4, 1.0), st.floats(0.4, 1.0), st.floats(0.4, 1.0)),
    "spin": st.floats(0.0, 6.28),
    "ambient": unit, "diffuse": unit, "specular": unit, "emissive": st.floats(0, 0.2),
    "shininess": st.sampled_from([0.0, 0.5, 1.0, 8.0, 32.0, 128.0, 1000.0]),
    "lights": st.lists(light, min_size=0, max_size=4),
    "eye": st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(0.5, 1)),
    "distance": st.floats(3.2, 6.0),
    "projection": st.sampled_from(["perspective", "orthographic"]),
    "specular_model": st.sampled_from(["phong", "blinn"]),
    "two_sided": st.booleans(),
    "shading": st.sampled_from(["flat", "gouraud", "phong"]),
})


def _mesh(p, material):
    model = rotation((1, 0.5, 0.2), p["spin"]) @ np.diag(list(p["scale"]) + [1.0])
    if p["mesh"].startswith("ico"):
        return gs.icosphere(int(p["mesh"][3:]), material=material, model_matrix=model)
    if p["mesh"] == "torus":
        return gs.torus(0.7, 0.25, 24, 12, material=material, model_matrix=model)
    rng = np.random.default_rng(p["seed"])
    centres = rng.uniform(-0.6, 0.6, (30, 1, 3))
    tri = (centres + rng.normal(scale=0.25, size=(30, 3, 3))).reshape(-1, 3)
    return gs.Mesh(tri, np.arange(90).reshape(-1, 3), material=material, model_matrix=model)


def build(p) -> gs.Scene:
    material = gs.Material(emissive=p["emissive"], ambient=p["ambient"], diffuse=p["diffuse"],
                           specular=p["specular"], shininess=p["shininess"])
    lights = []
    for x in p["lights"]:
        if x["kind"] == "directional":
            lights.append(gs.DirectionalLight(direction=x["direction"], intensity=x["intensity"]))
        elif x["kind"] == "point":
            lights.append(gs.PointLight(position=x["position"], intensity=x["intensity"],
                                        attenuation=x["attenuation"]))
        else:
            lights.append(gs.SpotLight(position=x["position"], direction=x["direction"],
                                       intensity=x["intensity"], attenuation=x["attenuation"],
                                       cutoff=x["cutoff"], exponent=x["exponent"]))
    eye = np.asarray(p["eye"]) / np.linalg.norm(p["eye"]) * p["distance"]
    cam = gs.Camera(eye=tuple(eye), fov_y=45.0, near=0.5, far=20.0, projection=p["projection"],
                    height=3.2)
    return gs.Scene(meshes=[_mesh(p, material)], lights=lights, camera=cam, ambient=0.7,
                    specular_model=p["specular_model"], two_sided=p["two_sided"])


def check(renderer, p):
    import warnings

    with warnings.catch_warnings():
        # a random scene may be degenerate, unlit or aim a light past its mesh: the warnings
        # say so, and what this test judges is that both backends draw the same image
        warnings.simplefilter("ignore", gs.MeshWarning)
        warnings.simplefilter("ignore", gs.RenderWarning)
        scene = build(p)
        gl = renderer.render(scene, p["shading"])
        ref = gs.render_reference(scene, p["shading"], SIZE)
    assert np.isfinite(gl.color).all() and np.isfinite(ref.color).all()
    # the float bound (docs/float-error.md): 3e-5 for varying interpolation and the float32
    # terms, plus ns times the float32 error of pow's base near its peak; with it, a pixel 1
    # level off whose float colours agree is a rounding tie, not an error (a 160x160 interior
    # of ~1000 px could not afford one otherwise)
    gs.assert_close(gl, ref, max_float_error=float_bound(p["shininess"]))


@pytest.fixture(scope="module")
def prop_renderer(make_renderer):
    return make_renderer(SIZE)


# make fuzz runs GLSHADE_PROPERTY_EXAMPLES random (never derandomised) examples
EXAMPLES = int(__import__("os").environ.get("GLSHADE_PROPERTY_EXAMPLES", "40"))


@settings(max_examples=EXAMPLES, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(p=params_strategy)
def test_random_scenes_match_the_reference(prop_renderer, p):
    try:
        check(prop_renderer, p)
    except Exception:
        REGRESSIONS.mkdir(exist_ok=True)
        (REGRESSIONS / "last-failure.json").write_text(json.dumps(p, indent=1))
        raise


@pytest.mark.parametrize("path", sorted(REGRESSIONS.glob("*.json")), ids=lambda p: p.stem)
def test_saved_regressions(prop_renderer, path):
    check(prop_renderer, json.loads(path.read_text()))

"""shading="adaptive" in the plan (no GL): the per-triangle bound of |Gouraud - Phong| holds
against |Gouraud - Phong| sampled inside every triangle with the NumPy twins, over the
accuracy sweep's surfaces and shininess range and every light type; the split covers every
triangle once; a bound scaled down fails the same check (negative control)."""
import helpers
import numpy as np
import pytest
from adaptive_check import sampled_error

import glshade as gs
from glshade.accuracy.sweep import SURFACES, material, sweep_scene
from glshade.plan.adaptive import LEVEL, error_bound, needs_fragments
from glshade.plan.draws import plan_draws
from glshade.plan.options import RenderOptions


def gouraud_draws(scene):
    return plan_draws(scene, (256, 256), RenderOptions(shading="gouraud")).draws


def bound_and_error(scene):
    out = [(error_bound(d), sampled_error(scene, d)) for d in gouraud_draws(scene)]
    return np.concatenate([b for b, _ in out]), np.concatenate([e for _, e in out])


def sweep_surface_mesh(surface, ns):
    s = SURFACES[surface]
    m = material(ns)
    if surface == "torus":
        return gs.torus(1.0, 0.35, 48, 24, material=m, model_matrix=s.model_matrix)
    return gs.icosphere(4, material=m, model_matrix=s.model_matrix)


@pytest.mark.parametrize("model", ["phong", "blinn"])
@pytest.mark.parametrize("ns", [1.0, 8.0, 32.0, 128.0, 1000.0])
@pytest.mark.parametrize("surface", ["sphere", "torus", "ellipsoid"])
def test_bound_holds_on_sweep_scenes(surface, ns, model):
    scene = sweep_scene(sweep_surface_mesh(surface, ns), model)
    bound, err = bound_and_error(scene)
    assert np.all(err <= bound + 1e-12), f"{int((err > bound).sum())} triangles exceed it"
    assert (bound <= LEVEL).mean() > 0.3, "most triangles of a fine mesh are vertex-lit"


LIGHTS = ["point", "spot", "mixed16", "ranged", "close"]


def light_case(name):
    if name == "ranged":
        return [gs.PointLight(position=(0.6, 0.5, 1.7), range=1.6, attenuation=(1, 0, 0.3)),
                gs.SpotLight(position=(-0.5, 1.0, 2.0), direction=(0.3, -0.5, -1.0),
                             cutoff=25.0, range=2.8)]
    if name == "close":     # a light just off the surface: L turns fast across triangles
        return [gs.PointLight(position=(0.2, 0.3, 1.08), attenuation=(0.2, 0, 1.0))]
    return helpers.light_set(name)


@pytest.mark.parametrize("two_sided", [False, True])
@pytest.mark.parametrize("lights", LIGHTS)
@pytest.mark.parametrize("mesh", ["ico4", "torus", "file"])
def test_bound_holds_for_every_light_type(mesh, lights, two_sided):
    scene = helpers.scene(mesh, "point", two_sided=two_sided).replace(lights=light_case(lights))
    bound, err = bound_and_error(scene)
    assert np.all(err <= bound + 1e-12)


def test_bound_holds_with_vertex_colours_and_ns_below_2():
    base = helpers.mesh("ico4", ns=1.5)
    rng = np.random.default_rng(4)
    mesh = gs.Mesh(base.positions, base.faces, base.normals,
                   colors=rng.uniform(0.2, 1.0, (len(base.positions), 3)), material=base.material)
    for model in ("phong", "blinn"):
        scene = helpers.scene("ico4", "mixed16", model=model).replace(meshes=[mesh])
        bound, err = bound_and_error(scene)
        assert np.all(err <= bound + 1e-12)


def test_a_smaller_bound_fails_the_check():
    """Negative control: the sampled error reaches at least 0.45 of the bound on some
    triangle, so a bound 2.2 times tighter -- or a missing term -- would be caught."""
    scene = sweep_scene(sweep_surface_mesh("sphere", 32.0), "phong")
    bound, err = bound_and_error(scene)
    smooth = np.isfinite(bound) & (bound > 1e-6)
    assert np.any(err[smooth] > 0.45 * bound[smooth])


def test_split_covers_every_triangle_once():
    scene = helpers.scene("ico5", "mixed16")
    plan = plan_draws(scene, (256, 256), RenderOptions(shading="adaptive"))
    parts = {d.key.shading: d.faces for d in plan.draws}
    assert set(parts) == {"gouraud", "phong"}
    both = np.sort(np.concatenate(list(parts.values())))
    np.testing.assert_array_equal(both, np.arange(scene.meshes[0].triangle_count))
    (vertex, fragment), = plan.split
    assert (vertex, fragment) == (len(parts["gouraud"]), len(parts["phong"]))
    assert "vertex-lit" in plan.choices[0] and str(fragment) in plan.choices[0]
    (g,) = gouraud_draws(scene)
    np.testing.assert_array_equal(np.flatnonzero(needs_fragments(g, 1.0)), parts["phong"])
    # a tighter budget sends more triangles to the fragment stage
    assert needs_fragments(g, 0.25).sum() > fragment


def test_cook_torrance_lights_highlights_per_fragment():
    scene = helpers.scene("ico4", "point", model="cook-torrance")
    (g,) = gouraud_draws(scene)
    frag = needs_fragments(g, 1.0)
    bound, err = bound_and_error(scene)
    assert np.all(err <= bound + 1e-12)
    assert frag.any() and (~frag).any(), "dark triangles still go vertex-lit"


def test_tabulated_brdf_is_lit_per_fragment():
    """The bound models the analytic lobes only: a Material(brdf=BrdfTable) mesh that a light
    reaches goes wholly to the fragment stage."""
    table = gs.BrdfTable(np.full((4, 5, 6), 0.2))
    scene = helpers.scene("ico3", "point")
    scene = scene.replace(meshes=[gs.icosphere(3, material=gs.Material(brdf=table))])
    (g,) = gouraud_draws(scene)
    assert g.key.brdf_table and needs_fragments(g, 1.0).all()

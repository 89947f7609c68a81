"""Deliberately wrong variants must fail the same comparison the real ones pass."""
import helpers
import numpy as np
import pytest

import glshade as gs


def _fails(a, b):
    with pytest.raises(AssertionError) as info:
        gs.assert_close(a, b)
    return str(info.value)


@pytest.mark.parametrize("shading", ["gouraud", "phong"])
def test_shininess_plus_one_fails(renderer, shading):
    scene = helpers.scene("ico3", "point", ns=32.0)
    gl = renderer.render(scene, shading)
    gs.assert_close(gl, gs.render_reference(scene, shading, renderer.size))
    wrong_mesh = helpers.mesh("ico3", ns=33.0)
    wrong = gs.render_reference(scene.replace(meshes=[wrong_mesh]), shading, renderer.size)
    assert "interior" in _fails(gl, wrong)


def test_spot_cutoff_half_a_degree_off_fails(renderer):
    scene = helpers.scene("ico3", "spot")
    gl = renderer.render(scene, "phong")
    gs.assert_close(gl, gs.render_reference(scene, "phong", renderer.size))
    spot = scene.lights[0]
    wider = gs.SpotLight(**{**spot.__dict__, "cutoff": spot.cutoff + 0.5})
    wrong = gs.render_reference(scene.replace(lights=[wider]), "phong", renderer.size)
    report = gs.diff(gl, wrong)
    assert report.interior.at_2_or_more > 20, "the cone edge must cross the sphere"
    _fails(gl, wrong)


def test_flipped_image_fails(renderer):
    scene = helpers.scene("torus", "point")
    gl = renderer.render(scene, "phong")
    ref = gs.render_reference(scene, "phong", renderer.size)
    gs.assert_close(gl, ref)
    flipped = gs.Frame(color=gl.color[::-1].copy(), mask=gl.mask[::-1].copy())
    assert "coverage" in _fails(flipped, ref)


def test_wrongly_skipped_specular_fails(renderer):
    """A reference that skips a term the scene needs is caught: the key is part of the check."""
    from dataclasses import replace

    from glshade.reference import renderer as reference

    scene = helpers.scene("ico3", "point")
    gl = renderer.render(scene, "phong")
    original = reference.plan_draws

    def skip_specular(*args, **kwargs):
        plan = original(*args, **kwargs)
        draws = tuple(replace(d, key=replace(d.key, specular=False)) for d in plan.draws)
        return replace(plan, draws=draws)

    try:
        reference.plan_draws = skip_specular
        wrong = gs.render_reference(scene, "phong", renderer.size)
    finally:
        reference.plan_draws = original
    _fails(gl, wrong)
    assert gl.keys != wrong.keys


def test_shifted_light_fails(renderer):
    scene = helpers.scene("ico3", "directional")
    gl = renderer.render(scene, "gouraud")
    d = np.asarray(scene.lights[0].direction) + [0.0, 0.01, 0.0]
    moved = scene.replace(lights=[gs.DirectionalLight(direction=tuple(d),
                                                      intensity=scene.lights[0].intensity)])
    _fails(gl, gs.render_reference(moved, "gouraud", renderer.size))

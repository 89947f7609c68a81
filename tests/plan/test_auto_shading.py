"""shading="auto": flat where lighting is constant per face, Gouraud where the edge-angle rule
says it stays within budget, Phong otherwise -- and the image meets the budget."""

import helpers

import glshade as gs


def _scene(mesh, lights):
    return gs.Scene(meshes=[mesh], lights=lights, camera=gs.Camera(eye=(0.3, 0.4, 3.6)),
                    ambient=0.5)


def test_faceted_mesh_under_directional_diffuse_light_is_flat(renderer):
    cube = gs.cube(1.2, material=gs.Material(specular=0),
                   model_matrix=helpers.rotation((1, 1, 0), 0.6))
    scene = _scene(cube, [gs.DirectionalLight(direction=(-1, -2, -3))])
    auto = renderer.render(scene, "auto")
    assert auto.keys[0].shading == "flat" and auto.choices[0].startswith("flat: ")
    gs.assert_close(auto, renderer.render(scene, "phong"))


def test_coarse_sphere_with_a_highlight_needs_phong(renderer):
    scene = _scene(gs.icosphere(2, material=gs.Material(specular=0.5, shininess=64)),
                   [gs.PointLight(position=(1, 1, 4))])
    auto = renderer.render(scene, "auto")
    assert auto.keys[0].shading == "phong", auto.choices
    assert "exceeds" in auto.choices[0]


def test_fine_diffuse_sphere_lit_from_the_eye_is_gouraud_and_within_budget(renderer):
    scene = _scene(gs.icosphere(5, material=gs.Material(specular=0.0)),
                   [gs.DirectionalLight(direction=(-0.3, -0.4, -3.6))])
    auto = renderer.render(scene, "auto")
    assert auto.keys[0].shading == "gouraud", auto.choices
    report = gs.diff(auto, renderer.render(scene, "phong"))
    assert report.interior.max <= 1


def test_auto_choice_is_the_same_in_the_reference(renderer):
    scene = _scene(gs.icosphere(2, material=gs.Material(specular=0.5, shininess=64)),
                   [gs.PointLight(position=(1, 1, 4))])
    gl = renderer.render(scene, "auto")
    ref = gs.render_reference(scene, "auto", renderer.size)
    assert gl.keys == ref.keys and gl.choices == ref.choices
    gs.assert_close(gl, ref)

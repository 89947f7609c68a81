"""Each skip is taken when it should be (read from the key / plan actually used), and images
with and without it agree within the accuracy targets (docs/design.md)."""
import helpers
import numpy as np
import pytest

import glshade as gs
from glshade.plan.draws import plan_draws
from glshade.plan.transforms import translation


def keys_of(renderer, scene, shading="phong", **kw):
    return renderer.render(scene, shading, **kw).keys


def test_code_skips_follow_the_scene(renderer):
    base = helpers.scene("ico3", "point")
    (key,) = keys_of(renderer, base)
    assert key.specular and key.attenuated and key.n_point == 1 and key.n_spot == 0
    dull = base.replace(meshes=[gs.icosphere(3, material=gs.Material(specular=0))])
    assert not keys_of(renderer, dull)[0].specular
    plain = base.replace(lights=[gs.PointLight(position=(1.5, 2, 3))])      # attenuation (1,0,0)
    assert not keys_of(renderer, plain)[0].attenuated
    sun = base.replace(lights=helpers.light_set("directional"))
    k = keys_of(renderer, sun)[0]
    assert (k.n_directional, k.n_point, k.n_spot, k.attenuated) == (1, 0, 0, False)
    ones = gs.icosphere(2)
    white = gs.Mesh(ones.positions, ones.faces, ones.normals,
                    colors=np.ones((len(ones.positions), 3)))
    assert not keys_of(renderer, base.replace(meshes=[white]))[0].vertex_colors
    flat_ns = base.replace(meshes=[gs.icosphere(3, material=gs.Material(shininess=0))])
    assert keys_of(renderer, flat_ns)[0].shininess_zero
    # the skips really change the program: every key above compiled its own
    assert len({key, keys_of(renderer, dull)[0], keys_of(renderer, plain)[0]}) == 3


def test_lights_that_cannot_contribute_are_dropped(renderer):
    scene = helpers.scene("ico3", "point")
    far = gs.PointLight(position=(5000.0, 0, 0), intensity=(1, 1, 1), attenuation=(0, 0, 1))
    dark = gs.PointLight(position=(0, 3, 3), intensity=0.0)
    miss = gs.SpotLight(position=(0, 0, 4), direction=(0, 1, 0), cutoff=10.0)  # points away
    hit = gs.SpotLight(position=(0, 0, 4), direction=(0, 0, -1), cutoff=10.0)
    busy = scene.replace(lights=list(scene.lights) + [far, dark, miss, hit])
    with pytest.warns(gs.RenderWarning, match="spot light's cone .* misses every mesh"):
        (key,) = keys_of(renderer, busy)
        assert (key.n_point, key.n_spot) == (1, 1), "far, dark and missing lights are culled"
        everything = renderer.render(busy, light_threshold=0.0)
        assert (everything.keys[0].n_point, everything.keys[0].n_spot) == (3, 2)
        culled = renderer.render(busy)
        gs.assert_close(culled, everything)
        gs.assert_close(culled, gs.render_reference(busy, "phong", renderer.size))


@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_back_face_culling_is_automatic_for_closed_meshes(renderer, shading):
    scene = helpers.scene("torus", "mixed16")
    auto = renderer.render(scene, shading)
    assert auto.culling == ("back",)
    none = renderer.render(scene, shading, cull="none")
    assert none.culling == ("none",)
    gs.assert_close(auto, none)
    gs.assert_close(auto, gs.render_reference(scene, shading, renderer.size))


def test_auto_culling_stays_off_where_it_could_show(renderer):
    scene = helpers.scene("ico3", "point")
    assert renderer.render(scene.replace(meshes=[gs.plane()])).culling == \
        ("none (mesh not watertight)",)
    assert renderer.render(scene.replace(two_sided=True)).culling == \
        ("none (two-sided lighting shows back faces)",)
    inside = scene.replace(camera=gs.Camera(eye=(0, 0, 0.2), target=(0, 0, -1), near=0.05))
    assert renderer.render(inside).culling == ("none (the near plane may cut the mesh open)",)
    with pytest.warns(UserWarning, match="not closed"):
        renderer.render(scene.replace(meshes=[gs.plane()]), cull="back")


def test_auto_culling_judges_the_near_plane_by_the_box_not_its_sphere(renderer):
    """A fitted camera's near plane hugs the bounding box: back faces are still culled; the
    limit is the box's nearest corner along the view axis (the sphere around the box reaches
    closer and kept culling off)."""
    scene = helpers.scene("ico3", "point")
    fitted = scene.replace(camera=gs.Camera.fit(scene.meshes))
    frame = renderer.render(fitted)
    assert frame.culling == ("back",)
    gs.assert_close(frame, renderer.render(fitted, cull="none"))
    mesh = scene.meshes[0]
    nearest = 3.0 - mesh.world_corners[:, 2].max()            # eye (0, 0, 3) looking down -z
    centre, radius = mesh.bounding_sphere
    assert 3.0 - centre[2] - radius < nearest - 0.05          # the sphere would say "cut"
    for near, culling in ((nearest - 0.01, "back"),
                          (nearest + 0.01, "none (the near plane may cut the mesh open)")):
        cam = gs.Camera(eye=(0, 0, 3), target=(0, 0, 0), near=near, far=10.0)
        assert renderer.render(scene.replace(camera=cam)).culling == (culling,)


def test_meshes_outside_the_frustum_are_not_drawn(renderer):
    scene = helpers.scene("ico3", "point")
    behind = gs.icosphere(2, model_matrix=translation((0, 0, 10.0)))   # behind the camera
    both = scene.replace(meshes=list(scene.meshes) + [behind])
    frame = renderer.render(both)
    assert frame.culling == ("back", "outside frustum") and len(frame.keys) == 1
    gs.assert_close(frame, renderer.render(scene))


@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
@pytest.mark.parametrize("lights", ["directional", "point", "mixed16"])
def test_general_program_gives_the_same_image(renderer, shading, lights):
    scene = helpers.scene("ico3", lights)
    special = renderer.render(scene, shading)
    general = renderer.render(scene, shading, specialize=False)
    gk, sk = general.keys[0], special.keys[0]
    assert gk.n_point >= 8 and gk.emissive and gk.vertex_colors and gk != sk
    gs.assert_close(general, special)
    gs.assert_close(general, gs.render_reference(scene, shading, renderer.size, specialize=False))


def test_256_mixed_lights(renderer):
    rng = np.random.default_rng(256)
    lights = []
    for i in range(256):
        pos = tuple(rng.uniform(-4, 4, 2)) + (rng.uniform(1.5, 5),)
        inten = tuple(rng.uniform(0.002, 0.01, 3))
        if i % 3 == 0:
            lights.append(gs.PointLight(position=pos, intensity=inten, attenuation=(1, 0.1, 0.02)))
        elif i % 3 == 1:
            lights.append(gs.DirectionalLight(direction=tuple(rng.normal(size=3)), intensity=inten))
        else:
            lights.append(gs.SpotLight(position=pos, direction=tuple(-np.array(pos)),
                                       intensity=inten, attenuation=(1, 0, 0.01), cutoff=30.0,
                                       exponent=4.0))
    scene = helpers.scene("ico3", "point").replace(lights=lights)
    plan = plan_draws(scene, renderer.size)
    key = plan.draws[0].key
    assert key.n_point + key.n_directional + key.n_spot == 256
    for shading in ("gouraud", "phong"):
        gl = renderer.render(scene, shading)
        gs.assert_close(gl, gs.render_reference(scene, shading, renderer.size),
                        max_float_error=2e-5 + 1e-7 * 32)

"""Tiled light lists on the GL backend against the reference (which sums the same lists),
against rendering with every light, a deliberately wrong list (negative control), the adaptive
path, frame metadata and the list texture's caching."""
import dataclasses

import numpy as np
import pytest

import glshade as gs
from glshade.bench.many_lights import many_light_scene
from glshade.gl.light_lists import LightListTexture

SIZE = (160, 120)


def mixed_scene():
    """The benchmark scene with 64 ranged point lights, plus ranged spot lights, one unranged
    attenuated point light and a directional light (every type reaches the tiled loop or the
    compile-time one)."""
    scene = many_light_scene(64, seed=2)
    extra = [gs.SpotLight(position=(x, -4.0, 3.0), direction=(0, 0.3, -1), cutoff=40.0,
                          exponent=4.0, intensity=(0.8, 0.7, 0.5), range=6.0)
             for x in (-10.0, 0.0, 10.0)]
    extra += [gs.PointLight(position=(0, 0, 6), intensity=(0.4,) * 3, attenuation=(1, 0.1, 0.02)),
              gs.DirectionalLight(direction=(0.3, 0.5, -1), intensity=(0.1,) * 3)]
    return scene.replace(lights=scene.lights + tuple(extra))


@pytest.fixture(scope="module")
def gl(make_renderer):
    return make_renderer(SIZE)


@pytest.fixture(scope="module")
def scene():
    return mixed_scene()


@pytest.fixture(scope="module")
def reference_tiled(scene):
    return gs.render_reference(scene, "phong", SIZE, light_lists="tiled")


def test_gl_tiled_matches_the_reference_with_the_same_lists(gl, scene, reference_tiled):
    frame = gl.render(scene, "phong", light_lists="tiled")
    assert frame.keys[0].tiled and frame.keys[0].n_spot == 3
    report = gs.diff(frame, reference_tiled)
    assert report.passed, report
    # the lists do cull: the floor's mean list is far below its 68 point / spot lights
    floor = [s for s in frame.light_lists if s.draw == 0][0]
    assert floor.lights == 68 and floor.mean < 0.3 * floor.lights


def test_tiled_equals_all_lights(gl, scene, reference_tiled):
    """Culling by range is exact: a light beyond its range adds exactly 0."""
    tiled = gl.render(scene, "phong", light_lists="tiled")
    tiled_color = np.array(tiled.color)
    every = gl.render(scene, "phong", light_lists="all")
    assert not any(k.tiled for k in every.keys) and every.light_lists == ()
    assert np.array_equal(np.asarray(tiled.mask), np.asarray(every.mask))
    assert np.abs(tiled_color - every.color).max() <= 1e-6
    ref_all = gs.render_reference(scene, "phong", SIZE, light_lists="all")
    assert np.abs(reference_tiled.color - ref_all.color).max() <= 1e-6


def drop_last_entry(lists):
    """The lists with every non-empty tile's last point light left out."""
    data = lists.data.copy()
    data[:lists.n_tiles, 1] = np.maximum(data[:lists.n_tiles, 1] - 1, 0)
    return dataclasses.replace(lists, data=data)


def test_a_wrong_list_is_a_gl_vs_reference_difference(make_renderer, scene, reference_tiled,
                                                      monkeypatch):
    """Negative control: GL reading lists that miss one light per tile fails the check."""
    upload = LightListTexture.upload
    monkeypatch.setattr(LightListTexture, "upload",
                        lambda self, lists: upload(self, [drop_last_entry(x) for x in lists]))
    with gs.Renderer(size=SIZE) as r:
        frame = r.render(scene, "phong", light_lists="tiled")
    report = gs.diff(frame, reference_tiled)
    assert not report.passed
    assert report.interior.at_2_or_more > 100, report


def test_adaptive_fragment_lit_part_is_tiled_and_matches_the_reference(gl, scene):
    frame = gl.render(scene, "adaptive", light_lists="tiled")
    tiled = [k for k in frame.keys if k.tiled]
    assert tiled and all(k.shading == "phong" for k in tiled)
    assert all(not k.tiled for k in frame.keys if k.shading == "gouraud")
    ref = gs.render_reference(scene, "adaptive", SIZE, light_lists="tiled")
    report = gs.diff(frame, ref)
    assert report.passed, report


def test_gouraud_keeps_per_mesh_culling(gl, scene):
    frame = gl.render(scene, "gouraud", light_lists="tiled")
    assert not any(k.tiled for k in frame.keys) and frame.light_lists == ()
    assert gs.diff(frame, gs.render_reference(scene, "gouraud", SIZE)).passed


def test_lists_upload_once_per_plan(make_renderer):
    scene = many_light_scene(16)
    with gs.Renderer(size=SIZE) as r:
        r.render(scene, "phong", light_lists="tiled")
        assert r.light_lists.uploads == 1 and r.light_lists.object_count == 1
        r.render(scene, "phong", light_lists="tiled")      # same plan: nothing uploads
        r.render(scene.replace(ambient=(0.5,) * 3), "phong", light_lists="tiled")   # same lists
        assert r.light_lists.uploads == 1
        moved = scene.replace(camera=dataclasses.replace(scene.camera, eye=(2.0, -28.0, 24.0)))
        r.render(moved, "phong", light_lists="tiled")
        assert r.light_lists.uploads == 2
        objects = r.gl_objects()
    assert objects > 0 and r.gl_objects() == 0


@pytest.mark.parametrize("projection", ["perspective", "orthographic", "reversed-Z"])
def test_lights_around_the_near_plane_and_orthographic_views(gl, scene, projection):
    """Ranged lights whose spheres hold the eye or cross the near plane (every tile, then the
    geometry boxes), in a perspective (standard and reversed-Z depth) and an orthographic view: GL
    with lists against the reference with the same lists, and against all lights."""
    cam = scene.camera
    near = [gs.PointLight(position=tuple(np.add(cam.eye, offset)), intensity=(0.6, 0.5, 0.4),
                          range=r) for offset, r in (((0, 0, 0), 30.0), ((0, 2, -1.5), 4.0))]
    if projection == "orthographic":
        cam = dataclasses.replace(cam, projection="orthographic", height=36.0)
    elif projection == "reversed-Z":
        cam = dataclasses.replace(cam, depth="reversed")
    s = scene.replace(lights=scene.lights + tuple(near), camera=cam)
    frame = gl.render(s, "phong", light_lists="tiled")
    assert frame.keys[0].tiled
    assert gs.diff(frame, gs.render_reference(s, "phong", SIZE, light_lists="tiled")).passed
    tiled_color = np.array(frame.color)
    assert np.abs(tiled_color - gl.render(s, "phong", light_lists="all").color).max() <= 1e-6

"""Lights with a range (no GL): validation, the NumPy range window, scene files, culling and
the variant key.  GL twins and GL-vs-reference images are in tests/gl and tests/reference."""
import math

import helpers
import numpy as np
import pytest

import glshade as gs
from glshade import lighting
from glshade.io.scenefile import SceneFileError, load_scene
from glshade.plan.culling import lights_for
from glshade.plan.lightset import light_block, pack_lights


@pytest.mark.parametrize("cls", [gs.PointLight, gs.SpotLight])
def test_range_is_optional_and_validated(cls):
    assert cls().range is None
    assert cls(range=2).range == 2.0
    for bad in (0.0, -1.0, math.inf, math.nan, "far"):
        with pytest.raises(gs.SceneError, match="^range: "):
            cls(range=bad)


def test_range_window_values():
    r = 2.0
    d = np.array([0.0, 1.0, 1.9, 2.0, 2.0 + 1e-12, 3.0, 1e30])
    w = lighting.range_window(d, r)
    np.testing.assert_allclose(w[:3], (1 - (d[:3] / r) ** 4) ** 2, rtol=1e-13)
    assert w[0] == 1.0
    assert np.all(w[3:] == 0.0), "exactly 0 from d = r on"
    assert np.all(lighting.range_window(d[:6], math.inf) == 1.0), "no range: exactly 1"
    # smooth: the window and its slope vanish at d = r
    eps = 1e-6
    assert lighting.range_window(r - eps, r) < 1e-10


def test_falloff_without_range_is_exactly_attenuation():
    rng = np.random.default_rng(0)
    Lv = rng.normal(size=(100, 3)) * 3
    coeffs = np.array([1.0, 0.05, 0.02])
    d = np.sqrt(np.sum(Lv * Lv, -1))
    plain = lighting.attenuation(coeffs, d)
    assert np.array_equal(lighting.falloff(coeffs, math.inf, Lv, True, True), plain)
    assert np.array_equal(lighting.falloff(coeffs, math.inf, Lv, True, False), plain)
    ranged = lighting.falloff(coeffs, 4.0, Lv, True, True)
    np.testing.assert_allclose(ranged, plain * lighting.range_window(d, 4.0), rtol=1e-15)
    assert np.all(ranged[d >= 4.0] == 0.0) and (d >= 4.0).any()


def test_key_and_block_carry_the_range():
    base = helpers.scene("ico3", "point")
    assert not gs.variant_key(base, base.meshes[0], "phong").ranged
    assert "#define RANGED 0" in gs.variant_key(base, base.meshes[0], "phong").prelude()
    ranged = base.replace(lights=[gs.PointLight(position=(1.5, 2, 3), range=9.0),
                                  gs.SpotLight(position=(0, 0, 3))])
    key = gs.variant_key(ranged, ranged.meshes[0], "phong")
    assert key.ranged and not key.attenuated and "#define RANGED 1" in key.prelude()
    block = light_block(pack_lights(ranged))
    # point_pos, point_I, point_att, then spot_pos, spot_dir, spot_I, spot_att, spot_cone
    assert block[2, 3] == np.float32(9.0) and block[6, 3] == np.inf


def test_ranged_light_out_of_reach_is_culled():
    scene = helpers.scene("ico3", "point")
    centre, radius = scene.meshes[0].bounding_sphere   # the box's sphere: radius sqrt(3)
    far = tuple(centre + (0.0, 0.0, radius + 5.0))     # 5 units from the bounding sphere
    reaches = gs.PointLight(position=far, range=5.01)
    misses = gs.PointLight(position=far, range=4.99)
    touches = gs.PointLight(position=far, range=5.0)  # d = r at the nearest point: window 0
    for light, kept in ((reaches, True), (misses, False), (touches, False)):
        s = scene.replace(lights=[light])
        assert (lights_for(s, s.meshes[0]) == (light,)) is kept, light
    # without the range the same light is kept (1/(1) falloff never reaches 0)
    s = scene.replace(lights=[gs.PointLight(position=far)])
    assert len(lights_for(s, s.meshes[0])) == 1
    spot = gs.SpotLight(position=far, direction=(0, 0, -1), range=4.5)
    assert lights_for(scene.replace(lights=[spot]), scene.meshes[0]) == ()


def test_scene_file_reads_range(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('[[meshes]]\nprimitive = "icosphere"\n\n'
                    '[[lights]]\nkind = "point"\nposition = [0, 0, 3]\nrange = 4.5\n\n'
                    '[[lights]]\nkind = "spot"\nposition = [0, 1, 3]\n\n')
    lights = load_scene(path).scene.lights
    assert lights[0].range == 4.5 and lights[1].range is None
    path.write_text('[[meshes]]\nprimitive = "icosphere"\n\n'
                    '[[lights]]\nkind = "spot"\nrange = -2\n')
    with pytest.raises(SceneFileError, match=r"lights\[0\]\.range: must be > 0"):
        load_scene(path)
    path.write_text('[[meshes]]\nprimitive = "icosphere"\n\n'
                    '[[lights]]\nkind = "directional"\nrange = 2\n')
    with pytest.raises(SceneFileError, match=r"lights\[0\]\.range: unknown key"):
        load_scene(path)

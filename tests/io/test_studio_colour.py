"""The mesh-file studio shows a metal preset in its own colour: a gold sphere rendered as
``glshade render sphere.stl --preset gold`` is gold -- the table's hue and saturation, and
bright enough (with the old key 0.85 / fill 0.3 / ambient 0.15 studio its brightest tenth was
sRGB (136, 109, 38), a dim olive; the table's gold is (192, 155, 58))."""
import colorsys

import numpy as np
import pytest
import trimesh

import glshade as gs
from glshade.io.studio import studio_scene
from glshade.model import presets


def brightest_tenth(path, preset):
    """sRGB (0..1) mean of the brightest tenth of the covered pixels, and the mean of all."""
    scene = studio_scene(path, (96, 96), preset=preset).scene
    frame = gs.render(scene, size=96, backend="reference")
    px = frame.to_uint8(srgb=True)[frame.mask].astype(float) / 255
    order = np.argsort(px.max(axis=1))
    return px[order[-len(px) // 10:]].mean(axis=0), px.mean(axis=0)


@pytest.mark.parametrize("name", ["gold", "copper", "brass"])
def test_a_metal_in_the_studio_has_the_tables_colour_and_brightness(tmp_path, name):
    path = tmp_path / "sphere.stl"
    trimesh.creation.icosphere(subdivisions=3).export(path)
    top, mean = brightest_tenth(path, name)
    table = np.array(presets.TABLE[name])
    hue, sat, val = colorsys.rgb_to_hsv(*top)
    want_hue, want_sat, want_val = colorsys.rgb_to_hsv(*table)
    assert abs(hue - want_hue) * 360 < 3.0, hue * 360
    assert abs(sat - want_sat) < 0.08, sat
    # as bright as the table's colour (within 8 %), not a dim olive
    assert val > 0.92 * want_val, (val, want_val)
    # and the sphere as a whole is not dark: its mean sRGB value over 0.7 of the table's
    assert max(mean) > 0.7 * want_val, (mean, want_val)

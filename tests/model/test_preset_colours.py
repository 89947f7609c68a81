"""The classic material tables are display-referred: presets decode them from sRGB, so the
rendered sRGB image of a preset has the table's hue and saturation (gold looks gold, not
khaki as when the table was used as linear RGB)."""
import colorsys

import numpy as np
import pytest

import glshade as gs
from glshade.io.studio import studio_lights
from glshade.model import presets
from glshade.model.mesh import srgb_to_linear


def test_colours_are_the_table_decoded_from_srgb():
    assert presets.TABLE["gold"] == (0.75164, 0.60648, 0.22648)   # as published
    for name, rgb in presets.TABLE.items():
        np.testing.assert_allclose(presets.COLOURS[name], srgb_to_linear(np.array(rgb)),
                                   rtol=0, atol=1e-15)
    assert presets.preset("gold").diffuse == pytest.approx(
        tuple(0.4 * c for c in presets.COLOURS["gold"]))


@pytest.mark.parametrize("name", ["gold", "copper", "bronze", "brass", "blue plastic"])
def test_a_rendered_preset_has_the_tables_hue_and_saturation(name):
    """The median colour of the mid-bright half of a lit sphere, sRGB-encoded as it is shown,
    against the table's own value: hue within 2 degrees, saturation within 0.06 (gold: 43.5
    degrees, 0.73 against 43.4, 0.70; used as linear it was 0.42)."""
    cam = gs.Camera(eye=(0, 0, 4), target=(0, 0, 0), fov_y=40)
    scene = gs.Scene(meshes=[gs.icosphere(4, material=presets.preset(name))], camera=cam,
                     lights=studio_lights(cam), ambient=(0.15, 0.15, 0.15))
    frame = gs.render(scene, size=(64, 64), backend="reference")
    px = frame.to_uint8(srgb=True)[frame.mask].astype(float) / 255
    lum = px.mean(axis=1)
    mid = px[(lum > np.percentile(lum, 40)) & (lum < np.percentile(lum, 60))]
    hue, sat, _ = colorsys.rgb_to_hsv(*np.median(mid, axis=0))
    want_hue, want_sat, _ = colorsys.rgb_to_hsv(*presets.TABLE[presets.PRESETS[name][1]])
    assert abs(hue - want_hue) * 360 < 2.0 and abs(sat - want_sat) < 0.06, (hue * 360, sat)

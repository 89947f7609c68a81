"""A preset and a brdf together are refused in Python as in scene files (Material's rule: a
brdf replaces diffuse and specular, so only the preset's ambient would remain)."""
import numpy as np
import pytest

import glshade as gs
from glshade.model import presets


def test_a_preset_with_a_brdf_is_refused_as_in_scene_files():
    table = gs.BrdfTable(np.ones((4, 5, 6, 3)))
    with pytest.raises(gs.SceneError, match=r"^brdf: cannot be combined with preset 'gold'"):
        presets.preset("gold", brdf=table)
    assert presets.preset("gold", brdf=None) == presets.preset("gold")
    assert gs.Material(ambient=presets.preset("gold").ambient, brdf=table).brdf is table

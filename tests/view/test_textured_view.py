"""The browser viewer does not sample texture maps yet: a textured scene still builds a page,
drawn untextured, with one RenderWarning saying so (glshade render / compare draw them)."""
import numpy as np
import pytest

import glshade as gs
from glshade.view.data import page_data


def test_a_textured_mesh_is_shown_untextured_with_a_warning():
    sphere = gs.uv_sphere(16, 8)
    texture = gs.Texture(np.zeros((4, 4, 3), np.uint8))
    mesh = gs.Mesh(sphere.positions, sphere.faces, normals=sphere.normals,
                   uvs=np.zeros((len(sphere.positions), 2)),
                   material=gs.Material(diffuse_map=texture), name="ball")
    scene = gs.Scene(meshes=[mesh], lights=[gs.PointLight(position=(1, 1, 3))])
    with pytest.warns(gs.RenderWarning, match="'ball' shown untextured"):
        data = page_data(scene, (64, 64))
    preludes = [s["prelude"] for s in data["shaders"].values()]
    assert preludes and all("#define DIFFUSE_MAP 0" in p for p in preludes)

"""``glshade compare --models``: the panel is exactly the three models' GL frames (and, with
--reference, gs.diff against the reference), the default scene shows the lesson, and scene
files carry the Cook-Torrance material keys."""
import numpy as np
import pytest
from PIL import Image

import glshade as gs
from glshade.cli.main import main
from glshade.compare import models as compare_models
from glshade.compare.panel import levels_from_heat
from glshade.io.scenefile import load_scene

SIZE = (96, 96)


@pytest.fixture(scope="module")
def default_scene():
    return load_scene(compare_models.DEFAULT_SCENE).scene


def crop(panel, box):
    x0, y0, x1, y1 = box
    return panel[y0:y1, x0:x1]


def test_panel_is_the_three_models_and_their_reference_diffs(tmp_path, capsys, default_scene):
    out = tmp_path / "models.png"
    assert main(["compare", "--models", "--reference", "-o", str(out), "--size", "96x96",
                 "--repeats", "1"]) == 0
    text = capsys.readouterr().out
    panel = np.asarray(Image.open(out).convert("RGB"))
    boxes = compare_models.panel_boxes(SIZE, reference=True)
    with gs.Renderer(size=SIZE) as r:
        frames = {m: r.render(default_scene.replace(specular_model=m), "phong")
                  for m in compare_models.MODELS}
    for model, frame in frames.items():
        np.testing.assert_array_equal(crop(panel, boxes[model]), frame.to_uint8(srgb=True))
        ref = gs.render_reference(default_scene.replace(specular_model=model), "phong", SIZE)
        err = gs.diff(frame, ref).error
        heat = crop(panel, boxes[f"{model} vs reference"])
        np.testing.assert_array_equal(levels_from_heat(heat, int(err.max())), err)
        assert f"GL vs reference, {model} (linear levels): interior max" in text
    assert "m 0.2, ior 1.5 (exact F), ks 1" in text and "ns 32, ks 1" in text
    assert "FAIL" not in text and f"panel -> {out}" in text


def test_default_scene_shows_fresnel(default_scene):
    """The back-right light's grazing highlight outshines the key light's under Cook-Torrance
    (Fresnel, 1/(4 N.V)); Phong gives both the same peak (ks S <= ks)."""
    c = compare_models.run(default_scene, (128, 128), repeats=1)
    spec = {}
    for model, frame in c.frames.items():
        red_free = frame.color[..., 1]               # red plastic: green is the highlight
        spec[model] = (red_free[:, :64].max(), red_free[:, 64:].max())
    key, back = spec["cook-torrance"]
    assert back > 1.5 * key
    key, back = spec["phong"]
    assert abs(back - key) < 0.4 * key


def test_scene_files_carry_cook_torrance_materials(tmp_path):
    path = tmp_path / "ct.toml"
    path.write_text('specular_model = "cook-torrance"\n[[meshes]]\nprimitive = "cube"\n'
                    'material = { preset = "gold", roughness = 0.15, ior = 2.0, '
                    'fresnel = "schlick" }\n')
    scene = load_scene(path).scene
    m = scene.meshes[0].material
    assert (scene.specular_model, m.roughness, m.ior, m.fresnel) == \
        ("cook-torrance", 0.15, 2.0, "schlick")
    path.write_text('[[meshes]]\nprimitive = "cube"\nmaterial = { roughness = 0 }\n')
    with pytest.raises(gs.SceneError, match=r"meshes\[0\]\.material\.roughness: must be >= "):
        load_scene(path)
    path.write_text('[[meshes]]\nprimitive = "cube"\nmaterial = { fresnel = "fast" }\n')
    with pytest.raises(gs.SceneError, match="fresnel: 'fast' is not one of exact, schlick"):
        load_scene(path)

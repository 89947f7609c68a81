"""The demo's side-by-side picture (``python -m glshade.compare.demo``, ``make demo``) ends
with the same heat-map as ``glshade diff --heatmap``: its colour bar, ticks and unit."""
import numpy as np
from PIL import Image

import glshade as gs
from glshade.compare.demo import default_scene, side_by_side


def test_side_by_side_heatmap_carries_the_diff_heatmaps_scale(tmp_path):
    scene = default_scene()
    with gs.Renderer(size=(64, 64)) as r:
        frames = [r.render(scene, sh) for sh in ("flat", "gouraud", "phong")]
    report = gs.diff(frames[1], frames[2])
    panel = side_by_side(frames, report, srgb=True)
    with Image.open(report.heatmap(tmp_path / "heat.png")) as im:
        heat = np.asarray(im.convert("RGB"))
    h, w = heat.shape[:2]
    assert w > 64 and h > 64                           # bar and labels beside, unit below
    np.testing.assert_array_equal(panel[:h, -w:], heat)
    np.testing.assert_array_equal(panel[:64, :64], frames[0].to_uint8(srgb=True))
    assert (panel[64:, :64] == 255).all()              # white under the shorter frames

"""The frame profile of make bench (glshade.bench.frame_profile): its hand-issued draw of
glshade's prepared program draws glshade's own frame, every workload is timed, and the
report carries each ratio the issue names."""
import numpy as np

from glshade.bench import frame_profile
from glshade.bench.speed import sphere_scene


def test_the_hand_issued_draw_is_glshades_frame(make_renderer):
    r = make_renderer((64, 48))
    scene = sphere_scene(3)
    by_hand = frame_profile.GlshadeProgramDraw(r, scene)
    rgba = by_hand.frame()
    assert rgba.shape == (48, 64, 4) and rgba.dtype == np.uint8
    frame = r.render(scene, dtype="uint8")
    np.testing.assert_array_equal(rgba[..., :3], frame.color)
    assert 0.1 < (rgba[..., 3] > 128).mean() < 0.9          # the sphere, not an empty frame
    srgb = frame_profile.GlshadeProgramDraw(r, scene, srgb=True).frame()
    np.testing.assert_array_equal(srgb[..., :3], r.render(scene, dtype="uint8", srgb=True).color)
    assert (srgb[..., :3] != rgba[..., :3]).any()           # GL encoded this one on write


def test_profile_rows_and_report(capsys):
    rows = frame_profile.profile(sizes=(32,), levels=(3,), frames=2)
    (row,) = rows
    assert row["size"] == 32 and row["triangles"] == 1280 and row["same_image"] is True
    assert set(row["ms"]) == set(frame_profile.WORKLOADS)
    assert all(v > 0 for v in row["ms"].values())
    ms = row["ms"]
    assert row["total"] == ms["glshade 8-bit"] / ms["raw"]
    assert abs(row["lighting"] * row["own"] - row["total"]) < 1e-12   # the split multiplies
    lines = frame_profile.report_lines(rows, 2)
    text = "\n".join(lines)
    for label in ("glshade / raw (≤ 1.10)", "depth / colour (≤ 1.15)", "sRGB / linear",
                  "| 32² | 1,280 |"):
        assert label in text
    assert frame_profile.main(["--quick", "--frames", "1"]) == 0
    assert "| 256² | 20,480 |" in capsys.readouterr().out

"""``glshade compare --split DIR``: each picture of the panel as its own file, exactly the frames
and gs.diff the panel shows, and the numbers as JSON."""
import json

import numpy as np
from PIL import Image

import glshade as gs
from glshade.cli.main import main
from glshade.compare import shading as compare
from glshade.compare.panel import Cell, layout, levels_from_heat
from glshade.io.scenefile import load_scene

SIZE = (160, 120)


def test_split_writes_the_frames_the_heat_map_and_the_numbers(tmp_path, capsys):
    out = tmp_path / "fig"
    assert main(["compare", "--size", "160x120", "--repeats", "1", "-o",
                 str(tmp_path / "panel.png"), "--split", str(out)]) == 0
    assert f"split -> {out}/ (gouraud.png, phong.png, diff.png, numbers.json)" in \
        capsys.readouterr().out
    scene = load_scene(compare.DEFAULT_SCENE).scene
    with gs.Renderer(size=SIZE) as r:
        g, p = r.render(scene, "gouraud"), r.render(scene, "phong")
    report = gs.diff(g, p, srgb=True)      # compare measures what it shows: sRGB levels
    for name, frame in (("gouraud", g), ("phong", p)):
        np.testing.assert_array_equal(np.asarray(Image.open(out / f"{name}.png")),
                                      frame.to_uint8(srgb=True))
    top = int(report.error.max())
    heat = np.asarray(Image.open(out / "diff.png").convert("RGB"))
    blank = Cell("gouraud_vs_phong", np.zeros((SIZE[1], SIZE[0], 3), np.uint8), [], top,
                 room=compare.ROOM["gouraud_vs_phong"])
    (w, h), boxes = layout([[blank]], 0)
    assert heat.shape == (h, w, 3)
    x0, y0, x1, y1 = boxes["gouraud_vs_phong"]
    np.testing.assert_array_equal(levels_from_heat(heat[y0:y1, x0:x1], top), report.error)
    numbers = json.loads((out / "numbers.json").read_text())
    covered = report.mask_a | report.mask_b
    gp = numbers["gouraud_vs_phong"]
    assert gp["encoding"] == "8-bit sRGB levels"
    assert gp["max"] == top and gp["pixels"] == int(covered.sum())
    assert gp["p99"] == float(np.percentile(report.error[covered], 99))
    assert gp["over_5"] == 100.0 * float((report.error[covered] > 5).sum()) / covered.sum()
    assert numbers["triangles"] == 80 + 20480 and set(numbers["ms_per_frame"]) == {"gouraud",
                                                                                    "phong"}


def test_split_with_the_reference_adds_its_pictures(tmp_path):
    out = tmp_path / "fig"
    assert main(["compare", "--size", "64x48", "--repeats", "1", "--reference", "-o",
                 str(tmp_path / "panel.png"), "--split", str(out)]) == 0
    names = sorted(f.name for f in out.iterdir())
    assert names == ["diff.png", "gl_vs_reference.png", "gouraud.png", "numbers.json",
                     "phong.png", "reference_gouraud.png", "reference_phong.png"]
    ref = json.loads((out / "numbers.json").read_text())["gl_vs_reference"]
    assert set(ref) == {"gouraud", "phong"} and all(v["within_targets"] for v in ref.values())


def test_split_refusals_are_one_line(tmp_path, capsys):
    (tmp_path / "file.png").write_bytes(b"x")
    assert main(["compare", "--split", str(tmp_path / "file.png"), "-o",
                 str(tmp_path / "p.png")]) == 2
    assert "--split: " in capsys.readouterr().err and not (tmp_path / "p.png").exists()
    assert main(["compare", "--models", "--split", str(tmp_path / "d"), "-o",
                 str(tmp_path / "p.png")]) == 2
    assert "not with --models" in capsys.readouterr().err

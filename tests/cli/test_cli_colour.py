"""Every PNG says how it is encoded; --srgb (default) / --linear on every command."""
import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import glshade as gs
from glshade.cli.main import main

ASSETS = Path(__file__).resolve().parents[2] / "assets"
SMALL = ["--size", "40x32"]


def chunks(path) -> dict:
    """PNG chunk tag -> data for the chunks before the image data."""
    data, out, i = Path(path).read_bytes(), {}, 8
    while i < len(data):
        n = int.from_bytes(data[i:i + 4], "big")
        out.setdefault(data[i + 4:i + 8].decode(), data[i + 8:i + 8 + n])
        i += 12 + n
    return out


def encoding(path) -> str:
    c = chunks(path)
    if "sRGB" in c:
        assert int.from_bytes(c["gAMA"], "big") == 45455
        return "srgb"
    assert "gAMA" in c, f"{path}: no colour metadata ({sorted(c)})"
    assert int.from_bytes(c["gAMA"], "big") == 100000
    return "linear"


@pytest.mark.parametrize("flag,expected", [([], "srgb"), (["--srgb"], "srgb"),
                                           (["--linear"], "linear")])
def test_render_and_compare_tag_their_encoding(tmp_path, flag, expected, capsys):
    png, npy = tmp_path / "r.png", tmp_path / "r.npy"
    assert main(["render", str(ASSETS / "torus.toml"), "-o", str(png), "-o", str(npy),
                 *SMALL, *flag]) == 0
    assert encoding(png) == expected
    pixels = np.asarray(Image.open(png))
    np.testing.assert_array_equal(pixels, gs.quantize(np.load(npy), srgb=expected == "srgb"))
    cmp = tmp_path / "c.png"
    assert main(["compare", str(ASSETS / "torus.toml"), "-o", str(cmp), *SMALL,
                 "--repeats", "1", *flag]) == 0
    assert encoding(cmp) == expected
    for bits in ("16",):
        assert main(["render", str(ASSETS / "torus.toml"), "-o", str(png), "--bits", bits,
                     *SMALL, *flag]) == 0
        assert encoding(png) == expected and Path(png).read_bytes()[24] == 16


def test_turntable_frames_are_tagged(tmp_path, capsys):
    out = tmp_path / "t.gif"
    assert main(["render", str(ASSETS / "torus.toml"), "--turntable", "2", "-o", str(out),
                 *SMALL, "--linear"]) == 0
    assert encoding(tmp_path / "t_000.png") == "linear" and out.is_file()


def test_library_png_writers_tag_their_encoding(tmp_path):
    frame = gs.Frame(color=np.full((4, 5, 3), 0.2, np.float32), mask=np.ones((4, 5), bool))
    assert encoding(frame.save(tmp_path / "s.png")) == "srgb"          # displays right
    assert encoding(frame.save(tmp_path / "lin.png", srgb=False)) == "linear"   # when asked
    assert encoding(frame.save(tmp_path / "s.png", srgb=True)) == "srgb"
    shown = tmp_path / "repr.png"
    shown.write_bytes(frame._repr_png_())
    assert encoding(shown) == "srgb"
    heat = gs.diff(frame, frame).heatmap(tmp_path / "heat.png")
    assert encoding(heat) == "srgb"


def test_sweep_writes_the_encoding_and_batch_defaults_to_srgb(tmp_path, capsys):
    scene = tmp_path / "torus.toml"
    scene.write_text((ASSETS / "torus.toml").read_text())
    linear = tmp_path / "lin.jsonl"
    assert main(["sweep", "turntable", str(scene), "-n", "2", "-o", str(linear), "--size",
                 "24x16", "--linear"]) == 0
    assert [json.loads(x)["srgb"] for x in linear.read_text().splitlines()] == [False, False]
    plain = tmp_path / "plain.jsonl"
    plain.write_text(json.dumps({"scene": "torus.toml", "output": "p.png",
                                 "size": [24, 16]}) + "\n")
    assert main(["batch", str(plain), "--no-progress"]) == 0
    assert encoding(tmp_path / "p.png") == "srgb"
    (tmp_path / "p.png").unlink()
    assert main(["batch", str(plain), "--no-progress", "--linear"]) == 0
    assert encoding(tmp_path / "p.png") == "linear"
    assert main(["batch", str(linear), "--no-progress"]) == 0      # each line's srgb wins
    outs = [json.loads(x)["output"] for x in linear.read_text().splitlines()]
    assert [encoding(tmp_path / o) for o in outs] == ["linear", "linear"]


def test_srgb_and_linear_exclude_each_other(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["render", str(ASSETS / "torus.toml"), "--srgb", "--linear"])
    assert exc.value.code == 2
    assert "not allowed with argument" in capsys.readouterr().err


def test_diff_refuses_pngs_of_different_encodings(tmp_path, capsys):
    lin, srgb = tmp_path / "lin.png", tmp_path / "srgb.png"
    assert main(["render", str(ASSETS / "torus.toml"), "-o", str(lin), *SMALL, "--linear"]) == 0
    assert main(["render", str(ASSETS / "torus.toml"), "-o", str(srgb), *SMALL]) == 0
    capsys.readouterr()
    assert main(["diff", str(lin), str(srgb)]) == 2
    assert "A is linear-encoded and B sRGB" in capsys.readouterr().err
    assert main(["diff", str(srgb), str(srgb)]) == 0 and main(["diff", str(lin), str(lin)]) == 0

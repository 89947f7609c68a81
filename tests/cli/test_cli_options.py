"""One option language across commands: WxH sizes, --shading auto, output folders
created, turntable frames beside -o, compare --samples, "did you mean"."""
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from glshade.accuracy.advise import main as advise_main
from glshade.cli.main import main

ASSETS = Path(__file__).resolve().parents[2] / "assets"
TORUS = str(ASSETS / "torus.toml")


def test_advise_takes_wxh(capsys):
    assert advise_main([TORUS, "--size", "48x32", "--frames", "1", "--max-triangles",
                        "3000"]) in (0, 1)
    assert "48x32" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        advise_main([TORUS, "--size", "48", "32"])
    assert "unrecognized arguments: 32" in capsys.readouterr().err


def test_render_shading_auto(tmp_path, capsys):
    assert main(["render", TORUS, "--shading", "auto", "-o", str(tmp_path / "a.png"),
                 "--size", "40x30"]) == 0
    assert ": auto, 40x30" in capsys.readouterr().out


def test_every_command_creates_its_output_folders(tmp_path, capsys):
    render = tmp_path / "r" / "deep" / "x.png"
    assert main(["render", TORUS, "-o", str(render), "--size", "24x16"]) == 0
    panel = tmp_path / "c" / "panel.png"
    assert main(["compare", TORUS, "-o", str(panel), "--size", "24x16", "--repeats", "1"]) == 0
    manifest = tmp_path / "m" / "jobs.jsonl"
    assert main(["sweep", "turntable", TORUS, "-n", "2", "-o", str(manifest)]) == 0
    heat = tmp_path / "h" / "heat.png"
    assert main(["diff", str(render), str(render), "--heatmap", str(heat)]) == 0
    assert all(p.is_file() for p in (render, panel, manifest))
    assert [p.name for p in tmp_path.rglob("*.tmp")] == []     # atomic writes: no leftovers


def test_turntable_frames_go_beside_the_output(tmp_path, monkeypatch, capsys):
    elsewhere = tmp_path / "cwd"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    out = tmp_path / "spin" / "t.png"
    assert main(["render", TORUS, "--turntable", "3", "-o", str(out), "--size", "24x16"]) == 0
    assert sorted(p.name for p in out.parent.iterdir()) == ["t.gif", "t_000.png", "t_001.png",
                                                            "t_002.png"]
    assert list(elsewhere.iterdir()) == []


def test_compare_samples(tmp_path, capsys):
    one, four = tmp_path / "1.png", tmp_path / "4.png"
    for path, n in ((one, "1"), (four, "4")):
        assert main(["compare", TORUS, "-o", str(path), "--size", "48x32", "--repeats", "1",
                     "--samples", n]) == 0
    a, b = (np.asarray(Image.open(p).convert("RGB")).astype(int) for p in (one, four))
    assert a.shape == b.shape and (a != b).any()     # MSAA smooths the silhouettes
    assert main(["compare", TORUS, "-o", str(one), "--reference", "--samples", "4"]) == 2
    assert "--samples: --reference compares aliased images" in capsys.readouterr().err


@pytest.mark.parametrize("argv,hint", [
    (["rendr", TORUS], "invalid choice: 'rendr'"),
    (["render", TORUS, "--shading", "phongg"], "invalid choice: 'phongg'"),
    (["render", TORUS, "--sizee", "10x10"], "unrecognized arguments: --sizee"),
])
def test_did_you_mean_for_commands_choices_and_options(argv, hint, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    err = capsys.readouterr().err
    assert exc.value.code == 2 and hint in err
    expected = {"rendr": "render", "phongg": "phong", "--sizee": "--size"}
    word = next(w for w in expected if w in hint)
    assert f"did you mean '{expected[word]}'?" in err


def test_did_you_mean_for_scene_keys_and_values(tmp_path, capsys):
    scene = tmp_path / "s.toml"
    scene.write_text('[[meshes]]\nprimitive = "cube"\nnormal = "smooth"\n')
    assert main(["render", str(scene)]) == 2
    assert "meshes[0].normal: unknown key (did you mean 'normals'?); allowed:" in \
        capsys.readouterr().err
    scene.write_text('[[meshes]]\nprimitive = "cube"\nmaterial = "brasss"\n')
    assert main(["render", str(scene)]) == 2
    assert "did you mean 'brass'?" in capsys.readouterr().err
    scene.write_text('[[meshes]]\nprimitive = "cube"\nqqq = 1\n')       # nothing close
    assert main(["render", str(scene)]) == 2
    assert "meshes[0].qqq: unknown key; allowed:" in capsys.readouterr().err


@pytest.mark.parametrize("argv, helper", [
    (["render", TORUS, "--sizee", "10x10"], "glshade render --help"),
    (["--debug", "diff", "a.png", "b.png", "--frob"], "glshade diff --help"),
    (["presets", "--all"], "glshade presets --help"),
    (["--frob"], "glshade --help"),
])
def test_an_unknown_option_points_to_its_subcommands_help(argv, helper, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    err = capsys.readouterr().err
    assert exc.value.code == 2 and err.rstrip().endswith(f"(see {helper})"), err

"""`glshade brdf` usability: "did you mean" for models and surfaces, the scene files' model
names, --size N or WxH, the usage line's program name, default output names and the
parameter listing of `simulate --help`."""
import subprocess
import sys

import numpy as np
import pytest

from glshade.brdf import micro, models
from glshade.brdf.command import _parser, main
from glshade.model.material import SPECULAR_MODELS


def one_line_error(capsys, argv):
    """(exit status, stderr) of main(argv); argparse's errors exit through SystemExit."""
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "Traceback" not in err
    return code, err


@pytest.mark.parametrize("argv, hint", [
    (["plot", "cook-torrence"], "did you mean 'cook-torrance'?"),
    (["plot", "blin"], "did you mean 'blinn'?"),
    (["simulate", "velvt", "-o", "x.npz"], "did you mean 'velvet'?"),
    (["simulate", "v-grooves", "--param", "bounce=single", "-o", "x.npz"],
     "did you mean 'bounces'?"),
    (["plot", "lambert", "--szie", "64"], "did you mean '--size'?"),
])
def test_did_you_mean(tmp_path, capsys, monkeypatch, argv, hint):
    monkeypatch.chdir(tmp_path)
    code, err = one_line_error(capsys, argv)
    assert code == 2 and hint in err, err
    assert err.startswith("glshade: error: ")       # the one prefix of every command
    assert not list(tmp_path.iterdir())
    code, err = one_line_error(capsys, ["plot", "zzzz"])
    assert code == 2 and "did you mean" not in err and "neither a model" in err


def test_scene_file_model_names_are_accepted(tmp_path, capsys):
    for name in SPECULAR_MODELS:                 # every name a scene file can give
        assert models.model_name(name) in models.MODELS
    wi, wo = np.array([0.3, 0.1, 0.9]), np.array([-0.2, 0.3, 0.8])
    assert models.evaluate("blinn", wi, wo, ns=10) == models.evaluate("blinn-phong", wi, wo,
                                                                       ns=10)
    assert main(["plot", "blinn", "--size", "48", "-o", str(tmp_path / "b.png")]) == 0
    assert (tmp_path / "b.png").stat().st_size > 10_000
    help_text = _parser().format_help() + _parser()._subparsers._group_actions[0] \
        .choices["plot"].format_help()
    assert "blinn-phong" in help_text and "blinn = blinn-phong" in help_text


def test_size_takes_n_or_wxh(capsys):
    parse = _parser().parse_args
    assert parse(["plot", "lambert", "--size", "200x120"]).size == (200, 120)
    assert parse(["plot", "lambert", "--size", "96"]).size == (96, 96)
    assert parse(["plot", "lambert"]).size == (320, 320)
    code, err = one_line_error(capsys, ["plot", "lambert", "--size", "12x"])
    assert code == 2 and "--size" in err and "WIDTHxHEIGHT" in err
    from glshade.brdf.plots import render_lobe
    assert render_lobe("lambert", {}, size=(40, 24), grid=8).shape == (24, 40, 3)
    assert render_lobe("lambert", {}, size=16, grid=8).shape == (16, 16, 3)


@pytest.mark.parametrize("argv, prog", [(["-m", "glshade", "brdf"], "glshade brdf"),
                                        (["-m", "glshade.brdf"], "python -m glshade.brdf")])
def test_usage_names_the_command_run(argv, prog):
    out = subprocess.run([sys.executable, *argv, "--help"], capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout.startswith(f"usage: {prog} "), out.stdout[:80]
    bad = subprocess.run([sys.executable, *argv, "plot", "nope"], capture_output=True,
                         text=True)
    assert bad.returncode == 2 and bad.stderr.startswith("glshade: error: plot: 'nope'")


def test_default_output_names(tmp_path, monkeypatch, capsys):
    """brdf-NAME.png in the current folder for a model (canonical name) and a file (stem)."""
    from glshade.brdf import gonio
    monkeypatch.chdir(tmp_path)
    assert main(["plot", "blinn", "--size", "32"]) == 0
    assert capsys.readouterr().out.strip() == "brdf-blinn-phong.png"
    (tmp_path / "files").mkdir()
    gonio.simulate(micro.LambertPlane(0.5), L=2, rays=4000, seed=1).save(
        tmp_path / "files" / "matte.npz")
    assert main(["plot", "files/matte.npz"]) == 0
    assert capsys.readouterr().out.strip() == "brdf-matte.png"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["brdf-blinn-phong.png",
                                                         "brdf-matte.png", "files"]
    assert main(["plot", "files/matte.npz", "-o", "files/matte.npz"]) == 2   # never an input
    assert "-o: files/matte.npz: unsupported extension '.npz'; use .png" in capsys.readouterr().err


def test_simulate_help_lists_each_parameter_once_with_its_meaning(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "--help"])
    assert exc.value.code == 0
    text = capsys.readouterr().out
    sections = text.split("\nlambert-plane:\n", 1)[1]
    for name, cls in micro.GEOMETRIES.items():
        params = cls().params()
        assert set(cls.param_help) == set(params), name       # none undocumented
        body = sections.split(f"{name}:\n", 1)[1] if name != "lambert-plane" else sections
        body = body.split(":\n", 1)[0]                          # up to the next surface
        for key, value in params.items():
            rows = [r for r in body.splitlines() if r.split()[:1] == [key]]
            assert len(rows) == 1, (name, key, rows)
            assert cls.param_help[key] in rows[0] and f"(default {value})" in rows[0]
    vg = text.split("\nv-grooves:\n", 1)[1].split("brushed-metal:")[0]
    assert "bounces      single (one reflection counts) or multi" in vg
    assert "max_bounces  with bounces=multi" in vg


def radial_labels(ax):
    """(texts, pixel boxes) of a polar axis' visible radial tick labels, after a draw."""
    ax.figure.canvas.draw()
    labels = [t for t in ax.yaxis.get_ticklabels() if t.get_visible() and t.get_text()]
    return [t.get_text() for t in labels], [t.get_window_extent() for t in labels]


def test_velvet_lobe_plot_radial_ticks_do_not_overlap(tmp_path):
    """Panel (a) of a velvet file's plot: few round radial ticks whose labels do not overlap
    (they read "0.20.1750.150.125..." before); the models' polar lobe uses the same ticks."""
    import matplotlib.pyplot as plt

    from glshade.brdf import gonio
    from glshade.brdf.fileplot import figure
    from glshade.brdf.plots import polar_lobe
    gonio.simulate(micro.Velvet(), L=8, rays=20_000, seed=5).save(tmp_path / "velvet.npz")
    fig = figure(tmp_path / "velvet.npz")
    lobe_fig = plt.figure(figsize=(4, 3))
    polar_lobe(lobe_fig.add_subplot(1, 1, 1, projection="polar"), "phong", {"ns": 5.0}, 45.0)
    try:
        for ax in (fig.axes[0], fig.axes[1], lobe_fig.axes[0]):
            texts, boxes = radial_labels(ax)
            assert 2 <= len(texts) <= 5, texts
            assert all(len(t) <= 5 for t in texts), texts
            for i, a in enumerate(boxes):
                for b in boxes[i + 1:]:
                    assert not a.overlaps(b), texts
    finally:
        plt.close(fig)
        plt.close(lobe_fig)

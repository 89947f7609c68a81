"""The ``glshade`` command: every command and every exit code.  Most cases call
``cli.main`` in-process (each subprocess costs ~1 s of imports); a representative few run
``python -m glshade`` and the console script for real.  GL tests never skip."""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import glshade as gs
from glshade.cli import main as cli
from glshade.cli.main import main

ASSETS = Path(__file__).resolve().parents[2] / "assets"
REPO = ASSETS.parent
SMALL = ["--size", "64x48"]


def glshade(*args, cwd=None):
    """Run ``python -m glshade ARGS`` in a subprocess; returns the CompletedProcess."""
    env = dict(os.environ)
    return subprocess.run([sys.executable, "-m", "glshade", *map(str, args)], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=120)


def png_depth(path) -> int:
    return Path(path).read_bytes()[24]


# ---- subprocess: the real command line -------------------------------------------------

def test_render_png_and_npy_in_a_subprocess(tmp_path):
    png, npy = tmp_path / "t.png", tmp_path / "t.npy"
    p = glshade("render", ASSETS / "torus.toml", "-o", png, "-o", npy, *SMALL)
    assert p.returncode == 0, p.stderr
    assert "torus.toml: phong, 64x48, 4096 triangles" in p.stdout
    color = np.load(npy)
    assert color.shape == (48, 64, 3) and color.dtype == np.float32
    assert png_depth(png) == 8
    # the default PNG is sRGB-encoded and says so; the .npy stays linear
    np.testing.assert_array_equal(np.asarray(Image.open(png)), gs.quantize(color, srgb=True))
    assert Image.open(png).info.get("srgb") == 0
    assert sorted(x.name for x in tmp_path.iterdir()) == ["t.npy", "t.png"]  # no temp files


def test_bad_input_in_a_subprocess_is_one_line_without_traceback(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[[meshes]]\nprimitive = "cube"\n[[lights]]\nkind = "spott"\n')
    p = glshade("render", bad, "-o", tmp_path / "x.png")
    assert p.returncode == 2 and p.stdout == ""
    assert p.stderr == (f"glshade: error: {bad}: lights[0].kind: 'spott' is not one of "
                        "point, directional, spot; did you mean 'spot'?\n")
    p = glshade("--debug", "render", bad, "-o", tmp_path / "x.png")
    assert p.returncode == 2 and "Traceback" in p.stderr


def test_diff_exit_codes_in_a_subprocess(tmp_path):
    a = np.full((8, 8, 3), 100 / 255, np.float32)
    b = a.copy()
    b[2, 3] += 3 / 255
    np.save(tmp_path / "a.npy", a)
    np.save(tmp_path / "b.npy", b)
    p = glshade("diff", tmp_path / "a.npy", tmp_path / "b.npy", "--heatmap", tmp_path / "h.png",
                "--linear")
    assert p.returncode == 1, p.stderr
    assert "FAIL: interior max 3 > 1 levels; 1.5625 % of interior pixels above 0 levels" \
        in p.stdout
    assert "worst pixel: row 2, col 3: 3 levels" in p.stdout and (tmp_path / "h.png").is_file()
    p = glshade("diff", tmp_path / "a.npy", tmp_path / "b.npy", "--max-levels", "3",
                "--max-fraction-above-0", "0.02", "--linear")
    assert p.returncode == 0, p.stdout
    assert "PASS (interior <= 3 levels, <= 2 % of interior pixels above 0" in p.stdout
    p = glshade("diff", tmp_path / "a.npy", tmp_path / "b.npy")     # float: sRGB by default
    assert "errors in 8-bit sRGB levels" in p.stdout and ": 2 levels (a " in p.stdout, p.stdout


def test_turntable_in_a_subprocess(tmp_path):
    p = glshade("render", ASSETS / "knot.toml", "--turntable", "4", "-o", tmp_path / "k.gif",
                "--size", "48x32", "--shading", "gouraud")
    assert p.returncode == 0, p.stderr
    assert "turntable" in p.stderr and "4/4" in p.stderr           # the progress bar
    assert "turntable of 4 views" in p.stdout and "ms/frame" in p.stdout
    frames = sorted(f.name for f in tmp_path.glob("k_*.png"))
    assert frames == [f"k_{i:03d}.png" for i in range(4)]
    with Image.open(tmp_path / "k.gif") as gif:
        assert gif.n_frames == 4 and gif.size == (48, 32) and gif.info.get("loop") == 0
    views = [np.asarray(Image.open(tmp_path / f)) for f in frames]
    assert not np.array_equal(views[0], views[1])                   # the camera moved


def test_info_presets_and_console_script(tmp_path):
    p = glshade("info")
    assert p.returncode == 0, p.stderr
    assert "EGL devices:" in p.stdout and "GL (default, EGL device" in p.stdout
    assert "limits: image sides up to" in p.stdout and "pixel budget of 67,108,864" in p.stdout \
        and "numpy " in p.stdout
    assert 'reversed-Z (camera depth = "reversed"): available (glClipControl' in p.stdout
    pyproject = (REPO / "pyproject.toml").read_text()
    assert 'glshade = "glshade.cli.main:main"' in pyproject
    script = Path(sys.executable).with_name("glshade")
    if os.environ.get("GLSHADE_EXPECT_INSTALLED") == "1":  # `make test`: the wheel's script
        p = subprocess.run([str(script), "presets"], capture_output=True, text=True)
        assert p.returncode == 0 and "red plastic" in p.stdout


# ---- in-process: each command and exit code --------------------------------------------

def test_python_m_glshade_is_the_cli():
    src = (Path(gs.__file__).with_name("__main__.py")).read_text()
    assert "from glshade.cli.main import main" in src


def test_render_backends_bits_and_srgb(tmp_path, capsys):
    gl, ref, deep = tmp_path / "gl.npy", tmp_path / "ref.npy", tmp_path / "deep.png"
    assert main(["render", str(ASSETS / "torus.toml"), "-o", str(gl), *SMALL]) == 0
    assert main(["render", str(ASSETS / "torus.toml"), "-o", str(ref), "--backend",
                 "reference", *SMALL]) == 0
    assert "NumPy reference" in capsys.readouterr().out
    gs.assert_close(np.load(gl), np.load(ref))
    assert main(["render", str(ASSETS / "torus.toml"), "-o", str(deep), "--bits", "16",
                 "--srgb", *SMALL]) == 0
    assert png_depth(deep) == 16


def test_render_adaptive_from_the_command_line_and_the_scene_file(tmp_path, capsys):
    text = (ASSETS / "torus.toml").read_text()
    scene = tmp_path / "torus.toml"
    scene.write_text('shading = "adaptive"\n' + text)
    from_file, flag, phong = tmp_path / "a.npy", tmp_path / "b.npy", tmp_path / "p.npy"
    assert main(["render", str(scene), "-o", str(from_file), *SMALL]) == 0
    assert ": adaptive," in capsys.readouterr().out
    assert main(["render", str(ASSETS / "torus.toml"), "-o", str(flag), "--shading",
                 "adaptive", *SMALL]) == 0
    assert main(["render", str(ASSETS / "torus.toml"), "-o", str(phong), *SMALL]) == 0
    assert np.array_equal(np.load(from_file), np.load(flag))
    assert np.abs(np.load(flag) - np.load(phong)).max() <= 1.0 / 255
    scene.write_text('shading = "adaptiv"\n' + text)
    assert main(["render", str(scene), *SMALL]) == 2
    assert "shading" in capsys.readouterr().err


def test_render_default_output_is_the_scene_stem_here(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["render", str(ASSETS / "knot.toml"), *SMALL]) == 0
    assert Image.open(tmp_path / "knot.png").size == (64, 48)


def test_interrupted_write_leaves_no_file(tmp_path, monkeypatch, capsys):
    import glshade.frame

    def half_then_interrupt(f, pixels, *chunks):
        f.write(b"\x89PNG partial")
        raise KeyboardInterrupt

    monkeypatch.setattr(glshade.frame, "_write_png", half_then_interrupt)
    out = tmp_path / "x.png"
    assert main(["render", str(ASSETS / "knot.toml"), "-o", str(out), *SMALL]) == 130
    assert list(tmp_path.iterdir()) == []
    assert capsys.readouterr().err == "glshade: interrupted\n"


def test_existing_output_is_replaced_atomically(tmp_path):
    out = tmp_path / "x.png"
    out.write_bytes(b"old")
    assert main(["render", str(ASSETS / "knot.toml"), "-o", str(out), *SMALL]) == 0
    assert Image.open(out).size == (64, 48) and list(tmp_path.iterdir()) == [out]


def test_diff_masks_and_png_inputs(tmp_path, capsys):
    a = np.zeros((6, 6, 3), np.uint8)
    b = a.copy()
    b[0, 0] = 200                                    # outside the mask: ignored
    Image.fromarray(a).save(tmp_path / "a.png")
    Image.fromarray(b).save(tmp_path / "b.png")
    mask = np.ones((6, 6), np.uint8)
    mask[0, 0] = 0
    np.save(tmp_path / "m.npy", mask)
    args = ["diff", str(tmp_path / "a.png"), str(tmp_path / "b.png")]
    assert main(args) == 1
    assert main(args + ["--mask", str(tmp_path / "m.npy")]) == 0
    full = tmp_path / "full.png"
    Image.fromarray(np.full((6, 6), 255, np.uint8)).save(full)
    assert main(args + ["--mask", str(tmp_path / "m.npy"), str(full)]) == 1  # coverage differs
    assert "1 coverage mismatches > 0" in capsys.readouterr().out


def test_presets_command(capsys):
    assert main(["presets"]) == 0
    out = capsys.readouterr().out
    assert "metal    ambient 0.25*c  diffuse 0.4*c  specular c  shininess 50" in out
    assert "red plastic" in out and "copper" in out


def test_info_names_the_failing_egl_step(capsys):
    assert main(["info", "--device", "99"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("glshade: error: step 'choose EGL device' failed: requested device "
                          "index 99") and "Pass device=None" in err


def test_bench_dispatch(monkeypatch, capsys):
    calls = []

    class Fake:
        @staticmethod
        def main(argv):
            calls.append(argv)
            return 0

    real_import = cli.importlib.import_module
    monkeypatch.setattr(cli.importlib, "import_module",
                        lambda name: Fake if name == "glshade.bench.report" else real_import(name))
    assert main(["bench", "speed", "--quick", "-o", "x.md"]) == 0
    assert calls == [["--quick", "-o", "x.md"]]
    monkeypatch.setitem(cli.BENCHES, "accuracy", "glshade.no_such_bench")
    assert main(["bench", "accuracy"]) == 2
    assert capsys.readouterr().err == (
        "glshade: error: bench accuracy: glshade.no_such_bench is not part of this glshade "
        "installation (No module named 'glshade.no_such_bench'); reinstall or update glshade\n")


def test_bench_help_reaches_the_real_benches(capsys):
    import importlib.util

    for which, module in cli.BENCHES.items():
        if importlib.util.find_spec(module) is None:  # written in parallel: a clear exit 2
            assert main(["bench", which, "-h"]) == 2
            assert f"{module} is not part of this glshade installation" in capsys.readouterr().err
            continue
        with pytest.raises(SystemExit) as info:
            main(["bench", which, "-h"])
        assert info.value.code == 0
        assert capsys.readouterr().out.startswith("usage: ")


def test_internal_error_exit_3(monkeypatch, capsys):
    def broken(args):
        raise RuntimeError("boom")

    monkeypatch.setattr(cli, "_presets", broken)  # main() builds its parser on each call
    assert main(["presets"]) == 3
    assert capsys.readouterr().err == ("glshade: internal error: RuntimeError: boom (rerun "
                                       "with --debug for the traceback and report it)\n")
    assert main(["--debug", "presets"]) == 3
    assert "Traceback" in capsys.readouterr().err


def test_frame_repr_png_is_the_8_bit_srgb_image():
    frame = gs.Frame(color=np.random.default_rng(0).random((5, 7, 3), np.float32),
                     mask=np.ones((5, 7), bool))
    import io

    data = frame._repr_png_()
    assert data.startswith(b"\x89PNG")
    shown = Image.open(io.BytesIO(data))          # what Jupyter shows: sRGB, tagged sRGB
    np.testing.assert_array_equal(np.asarray(shown), frame.to_uint8(srgb=True))
    assert shown.info.get("srgb") == 0


def test_no_command_writes_over_a_mesh_file(tmp_path):
    obj = tmp_path / "m.png"          # a mesh file can't be a PNG, but a link to one can
    shutil.copy(ASSETS / "knot.obj", tmp_path / "knot.obj")
    (tmp_path / "s.toml").write_text('[[meshes]]\nfile = "knot.obj"\n')
    obj.hardlink_to(tmp_path / "knot.obj")
    assert main(["render", str(tmp_path / "s.toml"), "-o", str(obj), *SMALL]) == 2
    assert (tmp_path / "knot.obj").read_bytes() == (ASSETS / "knot.obj").read_bytes()


def test_render_alpha_writes_coverage_and_diff_reads_it(tmp_path, capsys):
    scene = ASSETS / "torus.toml"
    rgba, rgb = tmp_path / "rgba.png", tmp_path / "rgb.png"
    base = ["render", str(scene), "--backend", "reference", *SMALL]
    assert main(base + ["-o", str(rgba), "--alpha"]) == 0
    assert main(base + ["-o", str(rgb)]) == 0
    frame = gs.render(gs.load_scene(scene).scene, size=(64, 48), backend="reference")
    with Image.open(rgba) as im:
        assert im.mode == "RGBA"
        np.testing.assert_array_equal(np.asarray(im)[..., 3] == 255, frame.mask)
    capsys.readouterr()
    assert main(["diff", str(rgb), str(rgba)]) == 0       # plain RGB: its coverage chunk
    out = capsys.readouterr().out
    assert "coverage: a: its coverage chunk (glCV, as glshade saved it); b: its alpha " \
        "channel" in out
    Image.open(rgb).save(rgb)                             # another tool's copy: no chunk
    assert main(["diff", str(rgb), str(rgba)]) == 0       # judged on rgba's alpha
    out = capsys.readouterr().out
    assert "coverage: b: its alpha channel; a: b's, and b's background elsewhere (a is plain " \
        "RGB)" in out
    from glshade.pixeldiff import interior_pixels

    assert f"interior:   {interior_pixels(frame.mask).sum()} px: max 0" in out


def test_diff_mask_may_come_anywhere(tmp_path, capsys):
    """``--mask`` takes one or two files; before A and B (or between them) it no longer
    swallows the images: every order gives the same verdict."""
    a = np.zeros((6, 6, 3), np.uint8)
    b = a.copy()
    b[0, 0] = 200                                    # outside the mask: ignored
    Image.fromarray(a).save(tmp_path / "a.png")
    Image.fromarray(b).save(tmp_path / "b.png")
    mask = np.ones((6, 6), np.uint8)
    mask[0, 0] = 0
    np.save(tmp_path / "m.npy", mask)
    A, B, M = (str(tmp_path / n) for n in ("a.png", "b.png", "m.npy"))
    for argv in ([A, B, "--mask", M], ["--mask", M, A, B], [A, "--mask", M, B],
                 ["--mask", M, M, A, B], [A, B, "--mask", M, M]):
        assert main(["diff", *argv]) == 0, argv
        assert "PASS" in capsys.readouterr().out, argv
    assert main(["diff", "--mask", M, A, B, "--max-levels", "0"]) == 0   # options after, too
    capsys.readouterr()
    assert main(["diff", "--mask", M, A]) == 2
    assert capsys.readouterr().err == ("glshade: error: diff: needs two images A and B (and, "
                                       "with --mask, one or two mask files): glshade diff A B "
                                       "[--mask MASK [MASK_B]]\n")


def test_bits_applies_to_the_png_of_png_and_npy_outputs(tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text('[[meshes]]\nprimitive = "icosphere"\nsubdivisions = 1\n[[lights]]\n'
                     'kind = "point"\n')
    png, npy = tmp_path / "x.png", tmp_path / "x.npy"
    assert main(["render", str(scene), "--bits", "16", "-o", str(png), "-o", str(npy),
                 "--size", "16x16"]) == 0
    from glshade.io.images import read_image

    assert read_image(png).dtype == np.uint16 and np.load(npy).dtype == np.float32

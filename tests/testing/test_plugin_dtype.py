"""The plugin renders 8-bit frames for PNG baselines: its baselines, verdicts and
failure pictures are byte for byte those of the float path, on several scenes and both
backends, and a perturbed scene shows the comparison is not blind."""
import re
import shutil

import numpy as np
import pytest
from helpers import ASSETS

SCENES = ["torus.toml", "spotlight.json", "materials.toml", "highlight_miss.toml"]
CONSUMER = """
import os
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).parent
CASES = [(s, sh) for s in {scenes!r} for sh in ("flat", "gouraud", "phong", "auto")]


@pytest.mark.parametrize("scene,shading", CASES)
def test_scene(scene, shading, glshade_renderer, glshade_snapshot):
    frame = glshade_renderer.render(HERE / scene, shading, size=(96, 72))
    assert frame.color.dtype == np.dtype(os.environ["WANT_DTYPE"])
    glshade_snapshot.assert_match(frame)
"""


@pytest.fixture
def consumer(pytester):
    for name in SCENES:
        shutil.copy(ASSETS / name, pytester.path / name)
    pytester.makepyfile(test_consumer=CONSUMER.format(scenes=SCENES))
    return pytester


def _run(pytester, monkeypatch, dtype, *args):
    """Outcomes {test id: passed} of one run with ini glshade_dtype ``dtype`` ("auto" renders
    uint8 here: the baselines are PNGs)."""
    monkeypatch.setenv("WANT_DTYPE", "uint8" if dtype == "auto" else dtype)
    result = pytester.runpytest_subprocess("-v", "-p", "no:cacheprovider", "-o",
                                           f"glshade_dtype={dtype}", *args)
    outcomes = dict(re.findall(r"::test_scene\[(\S+)\] (PASSED|FAILED)", result.stdout.str()))
    assert len(outcomes) == 4 * len(SCENES), result.stdout.str()
    return {k: v == "PASSED" for k, v in outcomes.items()}


def _files(folder):
    return {p.relative_to(folder).as_posix(): p.read_bytes()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def _perturb(pytester):
    """Move every scene's first light a little: some cases stay within tolerance, most not."""
    for name in SCENES:
        path = pytester.path / name
        text = path.read_text()
        moved = re.sub(r"(\"?(?:position|direction)\"?\s*[=:]\s*\[)(-?[\d.]+)",
                       lambda m: m.group(1) + str(float(m.group(2)) + 0.07), text, count=1)
        assert moved != text, name
        path.write_text(moved)


@pytest.mark.parametrize("backend", ["gl", "reference"])
def test_8bit_and_float_paths_give_identical_baselines_and_verdicts(consumer, monkeypatch,
                                                                    backend):
    be = ["--glshade-backend", backend]
    ok_float = _run(consumer, monkeypatch, "float32", "--glshade-update", *be,
                    "-o", "glshade_baseline_dir=float")
    ok_auto = _run(consumer, monkeypatch, "auto", "--glshade-update", *be,
                   "-o", "glshade_baseline_dir=eight")
    assert all(ok_float.values()) and all(ok_auto.values())
    base_float, base_8 = _files(consumer.path / "float"), _files(consumer.path / "eight")
    assert len(base_float) == 4 * len(SCENES)
    assert base_float == base_8                               # stored baselines: same bytes
    # the 8-bit path passes against the float path's baselines
    assert all(_run(consumer, monkeypatch, "auto", *be, "-o",
                    "glshade_baseline_dir=float").values())
    # negative control: a moved light fails (most of) the comparisons, alike on both paths,
    # with byte-identical failure pictures and reports
    _perturb(consumer)
    verdicts = {}
    for dtype in ("float32", "auto"):
        verdicts[dtype] = _run(consumer, monkeypatch, dtype, *be, "-o",
                               "glshade_baseline_dir=float", "--glshade-artifacts",
                               str(consumer.path / f"art-{dtype}"))
    assert verdicts["float32"] == verdicts["auto"]
    assert sum(not ok for ok in verdicts["auto"].values()) >= len(SCENES)
    art_float, art_8 = _files(consumer.path / "art-float32"), _files(consumer.path / "art-auto")
    assert len(art_float) >= 5 * len(SCENES) and art_float == art_8
    # ... and the byte comparison can fail: the perturbed frames' PNGs are other bytes
    actual = {k: v for k, v in art_8.items() if k.endswith("/actual.png")}
    assert actual and not set(actual.values()) & set(base_float.values())


def test_npy_baselines_render_float_and_an_8bit_frame_is_refused(pytester):
    pytester.makeini("[pytest]\nglshade_size = 40x30\n")
    pytester.makepyfile(test_npy=r"""
import numpy as np
import pytest
import glshade as gs

SCENE = gs.Scene(meshes=[gs.icosphere(1.0, 2)], lights=[gs.PointLight((2, 2, 4))])

def test_auto_follows_the_format(glshade_renderer, glshade_snapshot):
    frame = glshade_renderer.render(SCENE, "phong")
    assert frame.color.dtype == np.uint8              # png baselines: 8-bit
    with pytest.raises(ValueError, match=r"float \(\.npy\) baseline was asked for but the "
                                         "frame is 8-bit"):
        glshade_snapshot.assert_match(frame, format="npy")
    glshade_snapshot.assert_match(frame)
    f = glshade_renderer.render(SCENE, "phong", dtype="float32")   # float when asked
    assert f.color.dtype == np.float32
    glshade_snapshot.assert_match(f, format="npy")
    assert np.array_equal(f.to_uint8(), frame.color)
""")
    pytester.runpytest_subprocess("--glshade-update").assert_outcomes(passed=1)
    pytester.runpytest_subprocess().assert_outcomes(passed=1)
    pytester.makepyfile(test_npy="""
import numpy as np
import glshade as gs

def test_npy_session(glshade_renderer, glshade_snapshot):
    frame = glshade_renderer.render(gs.Scene(meshes=[gs.icosphere(1.0, 2)],
                                              lights=[gs.PointLight((2, 2, 4))]), "phong")
    assert frame.color.dtype == np.float32            # npy baselines: float
    glshade_snapshot.assert_match(frame)
""")
    args = ("-o", "glshade_baseline_format=npy")
    pytester.runpytest_subprocess("--glshade-update", *args).assert_outcomes(passed=1)
    pytester.runpytest_subprocess(*args).assert_outcomes(passed=1)
    assert np.load(pytester.path / "__baselines__" / "test_npy" / "test_npy_session.npy"
                   ).dtype == np.float32
    result = pytester.runpytest_subprocess("-o", "glshade_dtype=half")
    assert "glshade_dtype: expected auto, float32 or uint8, got 'half'" in result.stderr.str() \
        + result.stdout.str()

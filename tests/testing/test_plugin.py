"""The pytest plugin as a consumer project uses it: pytester runs a small suite that renders a
scene file and compares it with its stored baseline.  Each run is a subprocess (pytest's
in-process mode drops the modules a run imported, which would leave two copies of glshade's
classes), as a consumer's CI runs it."""
import json
import re
import shlex

import numpy as np
import pytest
from PIL import Image
from tolerance_cases import CASES, write_pair

SCENE = """size = [64, 48]
ambient = 0.15
[camera]
eye = [0, 0, 4]
[[meshes]]
primitive = "uv_sphere"
radius = 1.2
material = {{ preset = "plastic", color = {color}, shininess = 40 }}
[[lights]]
kind = "point"
position = [2, 2.5, 4]
"""

CONSUMER = """
from pathlib import Path

HERE = Path(__file__).parent


def test_sphere(glshade_renderer, glshade_snapshot):
    frame = glshade_renderer.render(HERE / "scene.toml", "phong")
    glshade_snapshot.assert_match(frame)
"""


@pytest.fixture
def consumer(pytester):
    pytester.makefile(".toml", scene=SCENE.format(color="[0.8, 0.3, 0.2]"))
    pytester.makepyfile(test_consumer=CONSUMER)
    return pytester


def _baseline(pytester, test="test_sphere", module="test_consumer"):
    return pytester.path / "__baselines__" / module / f"{test}.png"


def test_missing_baseline_fails_with_the_command_that_creates_it(consumer):
    result = consumer.runpytest_subprocess("--glshade-backend", "reference")
    result.assert_outcomes(failed=1)
    out = result.stdout.str()
    assert f"glshade baseline {_baseline(consumer)} does not exist; create it with:" in out
    command = "pytest --glshade-update --glshade-backend reference test_consumer.py::test_sphere"
    assert command in out
    # the command works as printed, and the baseline it writes then passes
    result = consumer.runpytest_subprocess(*shlex.split(command)[1:])
    result.assert_outcomes(passed=1)
    assert f"written (new): {_baseline(consumer)}" in result.stdout.str()
    with Image.open(_baseline(consumer)) as im:
        assert im.mode == "RGBA" and im.size == (64, 48)
        alpha = np.asarray(im)[..., 3]
    assert set(np.unique(alpha)) == {0, 255} and 0 < (alpha == 255).mean() < 1
    consumer.runpytest_subprocess("--glshade-backend", "reference").assert_outcomes(passed=1)


def test_changed_scene_fails_with_artifacts_and_summary(consumer):
    consumer.runpytest_subprocess("--glshade-update", "--glshade-backend",
                       "reference").assert_outcomes(passed=1)
    consumer.makefile(".toml", scene=SCENE.format(color="[0.8, 0.3, 0.25]"))
    art = consumer.path / "art"
    result = consumer.runpytest_subprocess("--glshade-backend", "reference", "--glshade-artifacts",
                                str(art), "--glshade-summary", "html")
    result.assert_outcomes(failed=1)
    out = result.stdout.str()
    folder = art / "test_consumer.py_test_sphere" / "test_sphere"
    for kind in ("expected", "actual", "heatmap", "panel"):
        assert f"  {kind}: {folder / (kind + '.png')}" in out
        with Image.open(folder / f"{kind}.png") as im:
            assert im.format == "PNG"
    assert "differs: interior max" in out and "coverage: a: its Frame's coverage; b: its " \
        "alpha channel" in out                                # the DiffReport summary
    assert "(a: this run's image; b: the baseline)" in out    # which side is which
    assert "a: this run's image; b: the baseline test_sphere.png" in \
        (folder / "report.txt").read_text()
    assert "accept the new image: pytest --glshade-update --glshade-backend reference " \
        "test_consumer.py::test_sphere" in out
    # __tracebackhide__: the user's line is the one shown, glshade's frames are not
    assert ">       glshade_snapshot.assert_match(frame)" in out
    assert "glshade/testing/snapshot.py" not in out and "glshade/pixeldiff.py" not in out
    page = (art / "summary.html").read_text()
    assert "1 of 1 failed" in page and 'src="test_consumer.py_test_sphere/test_sphere/' \
        'panel.png"' in page
    assert f"summary: {art / 'summary.html'}" in out
    # --glshade-update accepts the change and says so; the untouched run then passes
    result = consumer.runpytest_subprocess("--glshade-update", "--glshade-backend", "reference")
    result.assert_outcomes(passed=1)
    assert f"written (changed): {_baseline(consumer)}" in result.stdout.str()
    consumer.runpytest_subprocess("--glshade-backend", "reference").assert_outcomes(passed=1)


def test_a_baseline_from_one_backend_checks_the_other(consumer):
    consumer.runpytest_subprocess("--glshade-update").assert_outcomes(passed=1)            # GL
    made = _baseline(consumer).read_bytes()
    consumer.runpytest_subprocess("--glshade-backend", "reference").assert_outcomes(passed=1)
    _baseline(consumer).unlink()
    consumer.runpytest_subprocess("--glshade-update", "--glshade-backend",
                       "reference").assert_outcomes(passed=1)
    assert _baseline(consumer).read_bytes() != b"" and made
    consumer.runpytest_subprocess().assert_outcomes(passed=1)                              # GL


def test_update_leaves_matching_baselines_alone(consumer):
    consumer.runpytest_subprocess("--glshade-update", "--glshade-backend", "reference")
    before = _baseline(consumer).stat().st_mtime_ns
    result = consumer.runpytest_subprocess("--glshade-update", "--glshade-backend", "reference")
    result.assert_outcomes(passed=1)
    assert "written" not in result.stdout.str()
    assert _baseline(consumer).stat().st_mtime_ns == before


def test_names_formats_and_ini_options(pytester):
    pytester.makeini("[pytest]\nglshade_baseline_dir = golden\nglshade_size = 40x30\n")
    pytester.makepyfile(test_names="""
import numpy as np
import glshade as gs

def test_two(glshade_renderer, glshade_snapshot):
    scene = gs.Scene(meshes=[gs.icosphere(1.0, 2)])
    frame = glshade_renderer.render(scene, "gouraud")
    assert frame.size == (40, 30) and frame.color.dtype == np.uint8   # png baselines: 8-bit
    glshade_snapshot.assert_match(frame)
    glshade_snapshot.assert_match(glshade_renderer.render(scene, "gouraud", dtype="float32"),
                                  format="npy")
    glshade_snapshot.assert_match(frame.to_uint8(), name="rgb")
    import sys
    assert "moderngl" not in sys.modules     # the reference backend needs no GL at all
""")
    pytester.runpytest_subprocess("--glshade-update", "--glshade-backend",
                       "reference").assert_outcomes(passed=1)
    folder = pytester.path / "golden" / "test_names"
    assert sorted(p.name for p in folder.iterdir()) == [
        "test_two-2.npy", "test_two-rgb.png", "test_two.png"]
    assert np.load(folder / "test_two-2.npy").shape == (30, 40, 4)
    pytester.runpytest_subprocess("--glshade-backend", "reference").assert_outcomes(passed=1)


def test_unused_plugin_is_inactive(pytester):
    pytester.makepyfile(test_plain="""
import sys

def test_x():
    assert "moderngl" not in sys.modules and "glshade.gl.renderer" not in sys.modules
""")
    result = pytester.runpytest_subprocess("-p", "no:cacheprovider")
    result.assert_outcomes(passed=1)
    assert "glshade baselines" not in result.stdout.str()
    assert not (pytester.path / "__baselines__").exists()
    assert "glshade" in pytester.runpytest_subprocess("--help").stdout.str()


def test_the_tolerance_table_through_the_plugin(pytester):
    """The shared table (tests/tolerance_cases.py): same verdicts as gs.diff, assert_close and
    glshade diff (tests/frame/test_tolerance.py)."""
    folder = pytester.path / "__baselines__" / "test_table"
    folder.mkdir(parents=True)
    ids = {}
    for i, name in enumerate(CASES):
        pa, pb = write_pair(pytester.path, name, CASES[name])
        pb.rename(folder / f"test_case-{i}.png")
        ids[str(i)] = [pa.name, CASES[name][0][2]]
    (pytester.path / "cases.json").write_text(json.dumps(ids))
    pytester.makepyfile(test_table="""
import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

CASES = json.loads((Path(__file__).parent / "cases.json").read_text())

@pytest.mark.parametrize("i", list(CASES))
def test_case(i, glshade_snapshot):
    name, tol = CASES[i]
    a = np.asarray(Image.open(Path(__file__).parent / name))
    glshade_snapshot.assert_match(a, **tol)
""")
    lines = pytester.runpytest_subprocess("-v").stdout.lines
    outcomes = {}
    for line in lines:
        m = re.match(r"test_table.py::test_case\[(\d+)\] (PASSED|FAILED)", line)
        if m:
            outcomes[m.group(1)] = m.group(2) == "PASSED"
    assert outcomes == {str(i): ok for i, (_, ok) in enumerate(CASES.values())}


def test_size_mismatch_fails_with_pictures_and_update_replaces_it(pytester, monkeypatch):
    pytester.makepyfile(test_size="""
import os
import numpy as np

def test_grey(glshade_snapshot):
    h = int(os.environ.get("H", "20"))
    glshade_snapshot.assert_match(np.full((h, 30, 3), 90, np.uint8))
""")
    pytester.runpytest_subprocess("--glshade-update").assert_outcomes(passed=1)
    art = pytester.path / "art"
    monkeypatch.setenv("H", "24")            # the subprocess renders a taller image now
    result = pytester.runpytest_subprocess("--glshade-artifacts", str(art))
    result.assert_outcomes(failed=1)
    assert "differs: image sizes differ: a is 30x24, b is 30x20 pixels" in result.stdout.str()
    folder = art / "test_size.py_test_grey" / "test_grey"
    assert sorted(p.name for p in folder.iterdir()) == [
        "actual.png", "expected.png", "panel.png", "report.txt"]
    result = pytester.runpytest_subprocess("--glshade-update")
    assert "written (changed)" in result.stdout.str()
    pytester.runpytest_subprocess().assert_outcomes(passed=1)

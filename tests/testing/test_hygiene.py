"""Snapshot hygiene as pytest-mpl and syrupy users expect it: unused baselines listed at the end
of a run and pruned on request, the update list complete under pytest-xdist, an HTML summary of
every compared image, the suite's tolerance in the ini file, RMS/PSNR/FLIP on request."""
import re

import pytest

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

TWO = """
from pathlib import Path

HERE = Path(__file__).parent


def test_{first}(glshade_renderer, glshade_snapshot):
    glshade_snapshot.assert_match(glshade_renderer.render(HERE / "scene.toml", "phong"))


def test_flat(glshade_renderer, glshade_snapshot):
    glshade_snapshot.assert_match(glshade_renderer.render(HERE / "scene.toml", "flat"))
"""
REF = ("--glshade-backend", "reference")


@pytest.fixture
def suite(pytester):
    pytester.makefile(".toml", scene=SCENE.format(color="[0.8, 0.3, 0.2]"))
    pytester.makepyfile(test_two=TWO.format(first="sphere"))
    return pytester


def test_a_renamed_tests_baseline_is_reported_and_pruned(suite):
    suite.runpytest_subprocess("--glshade-update", *REF).assert_outcomes(passed=2)
    old = suite.path / "__baselines__" / "test_two" / "test_sphere.png"
    suite.makepyfile(test_two=TWO.format(first="ball"))          # the test is renamed
    result = suite.runpytest_subprocess("--glshade-update", *REF)
    result.assert_outcomes(passed=2)
    out = result.stdout.str()
    assert f"unused: {old}" in out and "delete them with pytest --glshade-prune" in out
    assert "test_flat.png" not in out.split("written (new)")[-1]   # used: not listed
    # a partial run cannot tell a deleted test from a deselected one: it stays quiet
    partial = suite.runpytest_subprocess("-k", "ball", *REF)
    partial.assert_outcomes(passed=1, deselected=1)
    assert "unused" not in partial.stdout.str()
    result = suite.runpytest_subprocess("--glshade-prune", *REF)
    result.assert_outcomes(passed=2)
    assert f"removed: {old}" in result.stdout.str() and not old.exists()
    assert (old.parent / "test_ball.png").exists() and (old.parent / "test_flat.png").exists()
    assert "glshade baselines" not in suite.runpytest_subprocess(*REF).stdout.str()


def test_xdist_lists_every_written_baseline_and_the_summary_every_image(suite):
    result = suite.runpytest_subprocess("-n", "2", "--glshade-update", *REF)
    result.assert_outcomes(passed=2)
    out = result.stdout.str()
    folder = suite.path / "__baselines__" / "test_two"
    for name in ("test_sphere.png", "test_flat.png"):
        assert f"written (new): {folder / name}" in out
    assert "2 baseline(s) written" in out
    suite.makefile(".toml", scene=SCENE.format(color="[0.8, 0.3, 0.25]"))   # phong changes too
    art = suite.path / "art"
    result = suite.runpytest_subprocess("-n", "2", "--glshade-summary", "html",
                                        "--glshade-artifacts", str(art), *REF)
    result.assert_outcomes(passed=0, failed=2)
    page = (art / "summary.html").read_text()
    assert "glshade snapshots: 2 of 2 failed" in page
    assert page.count('class="failed"') == 2 and page.count("panel.png\"><img") == 2
    # every comparison, passed ones too, with the baseline as its thumbnail
    suite.makefile(".toml", scene=SCENE.format(color="[0.8, 0.3, 0.2]"))
    result = suite.runpytest_subprocess("--glshade-summary", "html", "--glshade-artifacts",
                                        str(art), *REF)
    result.assert_outcomes(passed=2)
    page = (art / "summary.html").read_text()
    assert "0 of 2 failed" in page and page.count('<tr class="passed">') == 2
    assert re.search(r'<img src="\.\./__baselines__/test_two/test_flat\.png" width="160"', page)


def test_ini_tolerance_and_metrics(suite):
    suite.runpytest_subprocess("--glshade-update", *REF).assert_outcomes(passed=2)
    suite.makefile(".toml", scene=SCENE.format(color="[0.8, 0.3, 0.3]"))
    result = suite.runpytest_subprocess("--glshade-metrics", "rms,psnr,flip", *REF)
    result.assert_outcomes(failed=2)
    line = re.search(r"metrics: rms ([\d.]+) levels, psnr ([\d.]+) dB, flip ([\d.]+)",
                     result.stdout.str())
    assert line and float(line[1]) > 0 and 0 < float(line[2]) < 99 and float(line[3]) > 0
    suite.makeini("[pytest]\nglshade_tolerance = max_levels=40, max_fraction_above_0=1\n"
                  "    silhouette_max_levels=40\n")
    suite.runpytest_subprocess(*REF).assert_outcomes(passed=2)     # the suite's tolerance
    suite.makeini("[pytest]\nglshade_tolerance = max_level=2\n")
    result = suite.runpytest_subprocess(*REF)
    assert result.ret == pytest.ExitCode.USAGE_ERROR
    assert "glshade_tolerance: max_level: not a tolerance field; the fields are max_levels" in \
        result.stderr.str()
    suite.makeini("[pytest]\nglshade_metrics = rms ssim\n")
    result = suite.runpytest_subprocess(*REF)
    assert "glshade metrics: 'ssim' is not one of rms, psnr, flip" in result.stderr.str()

"""Snapshots of any image array: (H, W) grey, (H, W, 3) RGB and (H, W, 4) RGBA arrays are
written with --glshade-update and then compared (a grey array used to raise IndexError inside
glshade/testing); any other shape is refused with one clear message."""

CONSUMER = """
import numpy as np

ramp = np.linspace(0, 1, 6 * 8).reshape(6, 8)


def test_grey(glshade_snapshot):
    glshade_snapshot.assert_match(ramp.astype(np.float32))


def test_grey_uint8(glshade_snapshot):
    glshade_snapshot.assert_match((ramp * 255).astype(np.uint8))


def test_rgb(glshade_snapshot):
    glshade_snapshot.assert_match(np.dstack([ramp, ramp ** 2, 1 - ramp]))


def test_rgba(glshade_snapshot):
    alpha = np.zeros((6, 8)); alpha[1:5, 2:6] = 1
    glshade_snapshot.assert_match(np.dstack([ramp, ramp, ramp, alpha]))
"""

CHANGED = CONSUMER.replace("np.linspace(0, 1, 6 * 8)", "np.linspace(1, 0, 6 * 8)")

BAD = """
import numpy as np


def test_two_channels(glshade_snapshot):
    glshade_snapshot.assert_match(np.zeros((6, 8, 2)))
"""


def test_grey_rgb_and_rgba_arrays_are_written_then_compared(pytester):
    pytester.makepyfile(test_arrays=CONSUMER)
    result = pytester.runpytest_subprocess("--glshade-update")
    result.assert_outcomes(passed=4)
    folder = pytester.path / "__baselines__" / "test_arrays"
    assert sorted(p.name for p in folder.iterdir()) == \
        ["test_grey.png", "test_grey_uint8.png", "test_rgb.png", "test_rgba.png"]
    pytester.runpytest_subprocess().assert_outcomes(passed=4)
    pytester.makepyfile(test_arrays=CHANGED)              # a visible change fails each
    pytester.runpytest_subprocess().assert_outcomes(failed=4)


def test_other_shapes_are_refused_with_the_shapes_accepted(pytester):
    pytester.makepyfile(test_bad=BAD)
    for args in ((), ("--glshade-update",)):
        result = pytester.runpytest_subprocess(*args)
        result.assert_outcomes(failed=1)
        result.stdout.fnmatch_lines(["*takes a Frame or an image array of shape (H, W) (grey), "
                                     "(H, W, 3) (RGB) or (H, W, 4) (RGBA*got shape (6, 8, 2)*"])
        assert "IndexError" not in result.stdout.str()
    assert not (pytester.path / "__baselines__").exists()

"""glshade.testing.syrupy: syrupy snapshots judged by the Tolerance, not byte equality."""
import numpy as np
import syrupy  # noqa: F401  (in the test extra: a missing one fails here, it does not skip)

CONSUMER = """
import json
from pathlib import Path

import numpy as np
import glshade as gs
from glshade.testing.syrupy import GlshadeImageExtension

HERE = Path(__file__).parent


def image():
    m = np.zeros((40, 48), bool)
    m[5:35, 6:42] = True
    color = np.zeros((40, 48, 3), np.float32)
    color[m] = 0.5
    for r, c, v in json.loads((HERE / "changes.json").read_text()):
        color[r, c, 1] = v / 255
    return gs.Frame(color=color, mask=m)


def test_square(snapshot):
    assert image() == snapshot.use_extension(GlshadeImageExtension)


def test_loose(snapshot):
    assert image() == snapshot.use_extension(GlshadeImageExtension.with_tolerance(max_levels=9,
                                             max_fraction_above_0=1.0))
"""


def _changes(pytester, changes):
    import json

    (pytester.path / "changes.json").write_text(json.dumps(changes))


def test_syrupy_extension_uses_the_tolerance(pytester):
    pytester.makepyfile(test_syr=CONSUMER)
    _changes(pytester, [])
    result = pytester.runpytest_subprocess("--snapshot-update")
    result.assert_outcomes(passed=2)
    snap = pytester.path / "__snapshots__" / "test_syr" / "test_square.png"
    from glshade.io.images import read_image

    arr = read_image(snap)
    assert arr.shape == (40, 48, 4) and (arr[..., 3] == 255).sum() == 30 * 36
    pytester.runpytest_subprocess().assert_outcomes(passed=2)
    # 1 level on one interior pixel: different bytes, within the tolerance
    _changes(pytester, [[20, 20, 128]])
    pytester.runpytest_subprocess().assert_outcomes(passed=2)
    assert np.array_equal(read_image(snap), arr)            # not rewritten
    # 5 levels: over the default tolerance, within test_loose's
    _changes(pytester, [[20, 20, 133]])
    result = pytester.runpytest_subprocess()
    result.assert_outcomes(passed=1, failed=1)
    out = result.stdout.str()
    assert "FAIL: interior max 5 > 1 levels" in out and "test_square" in out

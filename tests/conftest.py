"""Shared fixtures.  GL tests never skip: if EGL cannot be created they fail, saying why."""
import os
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))  # for `import helpers` (not the repo root)

from hypothesis import settings

import glshade as gs

# Property tests explore new random examples on every local run; under CI (CI=true) they run a
# fixed, derandomised set, so a red CI always means the change, never the dice.  A local failure
# is written to tests/regressions/last-failure.json and replayed (tests/regressions/README.md).
# `make fuzz` sets GLSHADE_HYPOTHESIS_PROFILE=fuzz: random examples even under CI=true, and no
# example database (every run explores afresh; a failure is still saved and replayed).
settings.register_profile("ci", derandomize=True, print_blob=True)
settings.register_profile("fuzz", derandomize=False, database=None, print_blob=True)
if os.environ.get("GLSHADE_HYPOTHESIS_PROFILE"):
    settings.load_profile(os.environ["GLSHADE_HYPOTHESIS_PROFILE"])
elif os.environ.get("CI", "").lower() in ("1", "true", "yes"):
    settings.load_profile("ci")


def _renderer(size):
    try:
        return gs.Renderer(size=size)
    except gs.EGLError as exc:
        pytest.fail(f"cannot create the headless GL renderer: {exc}\n"
                    "GL tests do not skip; install Mesa's EGL (make system) and retry.",
                    pytrace=False)


@pytest.fixture(scope="session")
def renderer():
    """One 256x256 GL renderer for the whole session."""
    r = _renderer((256, 256))
    yield r
    r.close()


@pytest.fixture(scope="session")
def make_renderer():
    """Factory for renderers of other sizes, closed at session end."""
    made = []

    def make(size=(256, 256), **kwargs):
        r = _renderer(size) if not kwargs else gs.Renderer(size=size, **kwargs)
        made.append(r)
        return r

    yield make
    for r in made:
        r.close()

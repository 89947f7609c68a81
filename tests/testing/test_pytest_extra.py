"""``pip install 'glshade[pytest]'`` is enough for the plugin: a suite using both fixtures, on
GL and on the reference backend, imports nothing outside glshade's core dependencies, pytest
and what those depend on (no Dask, matplotlib, Playwright, syrupy...)."""
import json
import re
import subprocess
import sys
from importlib import metadata

if sys.version_info >= (3, 11):
    import tomllib
else:
    import tomli as tomllib

from helpers import ASSETS

ROOT = ASSETS.parent
SUITE = """
import json
import sys
from pathlib import Path

def test_scene(glshade_renderer, glshade_snapshot):
    frame = glshade_renderer.render(Path(__file__).parent / "torus.toml", "phong")
    glshade_snapshot.assert_match(frame, name="phong")
    glshade_snapshot.assert_match(frame.to_uint8(), name="array")

def test_zz_modules():   # runs last: what the session imported
    names = sorted({m.split(".")[0] for m in sys.modules})
    (Path(__file__).parent / "modules.json").write_text(json.dumps(names))
"""


def _name(requirement: str) -> str:
    return re.split(r"[\s<>=!~;\[(]", requirement, maxsplit=1)[0].lower().replace("_", "-")


def _closure(names) -> set[str]:
    """The distributions ``names`` need, transitively (their unconditional requirements)."""
    todo, seen = list(names), set()
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        for req in metadata.requires(name) or []:
            if "extra ==" not in req and (";" not in req or _marker_holds(req)):
                todo.append(_name(req))
    return seen


def _marker_holds(req: str) -> bool:
    from packaging.requirements import Requirement

    return Requirement(req).marker.evaluate()


def test_the_pytest_extra_is_pytest_alone():
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"][
        "optional-dependencies"]
    assert [_name(r) for r in extras["pytest"]] == ["pytest"]


def test_a_plugin_suite_imports_only_core_and_pytest_packages(pytester, monkeypatch):
    (pytester.path / "torus.toml").write_text((ASSETS / "torus.toml").read_text())
    pytester.makepyfile(test_suite=SUITE)
    allowed = _closure(["glshade", "pytest"])
    startup = set(json.loads(subprocess.run(   # what this interpreter imports anyway (.pth)
        [sys.executable, "-c", "import sys, json; print(json.dumps([m.split('.')[0] for m in "
         "sys.modules]))"], capture_output=True, text=True, check=True).stdout))
    # as where glshade is the only plugin installed (this venv also has hypothesis and syrupy)
    monkeypatch.setenv("PYTEST_DISABLE_PLUGIN_AUTOLOAD", "1")
    for backend in ("gl", "reference"):
        pytester.runpytest_subprocess("-p", "glshade.testing.plugin", "--glshade-update",
                                      "--glshade-backend", backend).assert_outcomes(passed=2)
        modules = set(json.loads((pytester.path / "modules.json").read_text())) - startup
        owners = metadata.packages_distributions()
        used = {_name(d) for m in modules for d in owners.get(m, [])}
        assert used - allowed == set(), backend
        assert "glshade" in used and "pytest" in used and "pillow" in used
        assert not {"matplotlib", "dask", "playwright", "syrupy"} & used
    # the check can fail: the test extra's packages are outside the closure
    assert not {"matplotlib", "dask", "playwright", "syrupy", "hypothesis"} & allowed

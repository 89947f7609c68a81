"""Tutorial: pixel-diff tests in CI (docs/tutorials/pixel-diff-ci.md)."""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import tutorial_args

FIGURES, SMALL = tutorial_args.parse(__doc__)
ASSETS = Path(__file__).resolve().parents[2] / "assets"


def pytest(*args: str) -> int:
    """Run pytest in project/ as CI would, printing its report; returns its exit status.
    Only glshade's plugin is loaded: the project needs no other, and the other plugins of
    glshade's own test environment (hypothesis, xdist, ...) would only add start-up time."""
    env = dict(os.environ, PYTEST_DISABLE_PLUGIN_AUTOLOAD="1")
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           "-p", "glshade.testing.plugin", *args], cwd="project", env=env,
                          capture_output=True, text=True)
    print(done.stdout[-1500:], done.stderr[-500:], sep="")
    return done.returncode


# --8<-- [start:project]
project = Path("project")
(project / "tests").mkdir(parents=True, exist_ok=True)
shutil.copy(ASSETS / "torus.toml", project / "tests" / "torus.toml")   # the scene under test
(project / "pytest.ini").write_text("[pytest]\nglshade_size = 160x120\n")
(project / "tests" / "test_torus.py").write_text('''\
from pathlib import Path

SCENE = Path(__file__).parent / "torus.toml"


def test_torus(glshade_renderer, glshade_snapshot):
    frame = glshade_renderer.render(SCENE, "phong")
    glshade_snapshot.assert_match(frame)


def test_torus_gouraud(glshade_renderer, glshade_snapshot):
    glshade_snapshot.assert_match(glshade_renderer.render(SCENE, "gouraud"))
''')
# --8<-- [end:project]

# --8<-- [start:first-run]
assert pytest() == 1                      # no baselines yet: fails, naming the command
assert pytest("--glshade-update") == 0    # writes tests/__baselines__/test_torus/*.png
assert pytest() == 0                      # compares with them: passes
# --8<-- [end:first-run]

# --8<-- [start:break]
scene = project / "tests" / "torus.toml"
scene.write_text(scene.read_text().replace("rotate = [60, 0, 20]", "rotate = [63, 0, 20]"))
assert pytest("--glshade-artifacts", "../artifacts", "--glshade-summary", "html") == 1
panel = next(Path("artifacts").rglob("panel.png"))
shutil.copy(panel, FIGURES / "ci-failure-panel.png")
print("summary page:", next(Path("artifacts").rglob("summary.html")))
# --8<-- [end:break]

# --8<-- [start:reference]
# the same baselines hold without GL: the NumPy reference backend, within the targets
scene.write_text(scene.read_text().replace("rotate = [63, 0, 20]", "rotate = [60, 0, 20]"))
assert pytest("--glshade-backend", "reference") == 0
# --8<-- [end:reference]

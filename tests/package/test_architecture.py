"""The package's walls (docs/architecture.md): import-linter's contracts hold, each one fails
when a real violation is put into a copy of the tree, there is no import cycle, and the NumPy
reference backend renders where moderngl cannot be imported."""
import re
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent


def _lint(root: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(BIN / "lint-imports"), "--no-cache"], cwd=root,
                          capture_output=True, text=True, timeout=120)


def _copy_tree(tmp_path: Path) -> Path:
    dst = tmp_path / "checkout"
    for name in ("glshade", "scripts"):
        shutil.copytree(ROOT / name, dst / name,
                        ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", dst / "pyproject.toml")
    return dst


def test_import_contracts_hold():
    result = _lint(ROOT)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Contracts: 4 kept, 0 broken." in result.stdout, result.stdout


# (file to change, line to add, the contract that must break)
VIOLATIONS = {
    "model imports gl": ("glshade/model/primitives.py",
                         "from glshade.gl import renderer as _gl_renderer",
                         "Layers (docs/architecture.md)"),
    "reference imports moderngl": ("glshade/reference/raster.py", "import moderngl",
                                   "Only glshade.gl touches GL"),
    "gl imports reference": ("glshade/gl/target.py", "from glshade.reference import raster",
                             "independent of each other"),
    "private name": ("glshade/io/outputs.py",
                     "from glshade.model.mesh import _warn_degenerate",
                     "underscore names"),
    "private attribute": ("glshade/io/outputs.py",
                          "from glshade.model import mesh as _m\n_check = _m._warn_degenerate",
                          "underscore names"),
    "dotted private attribute": ("glshade/plan/culling.py",
                                 "import glshade.model.mesh\n"
                                 "_check = glshade.model.mesh._warn_degenerate",
                                 "underscore names"),
    "package root": ("glshade/compare/panel.py", "import glshade", "underscore names"),
}


@pytest.mark.parametrize("case", sorted(VIOLATIONS))
def test_each_contract_catches_its_violation(tmp_path, case):
    path, line, contract = VIOLATIONS[case]
    tree = _copy_tree(tmp_path)
    target = tree / path
    target.write_text(target.read_text() + f"\n{line}  # injected by the test\n")
    result = _lint(tree)
    assert result.returncode != 0, f"{case}: lint-imports passed\n{result.stdout}"
    broken = result.stdout.split("Broken contracts", 1)[-1]
    assert contract in broken, result.stdout
    counts = re.search(r"Contracts: (\d+) kept, (\d+) broken", result.stdout)
    assert counts and int(counts.group(2)) >= 1 and sum(map(int, counts.groups())) == 4


def test_no_import_cycles():
    result = subprocess.run([sys.executable, "scripts/import_cycles.py", "glshade"], cwd=ROOT,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
    assert result.stdout.startswith("0 import cycles among "), result.stdout


def test_cycle_counter_finds_an_injected_cycle(tmp_path):
    tree = _copy_tree(tmp_path)
    variant = tree / "glshade/plan/variant.py"  # draws imports variant; now the other way too
    variant.write_text(variant.read_text() + "\nfrom glshade.plan import draws  # injected\n")
    result = subprocess.run([sys.executable, "scripts/import_cycles.py", "glshade"], cwd=tree,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 1, result.stdout + result.stderr
    assert "glshade.plan.draws <-> glshade.plan.variant" in result.stdout, result.stdout
    assert "1 import cycles" in result.stdout


BLOCK_MODERNGL = textwrap.dedent("""
    import sys
    class Block:
        def find_spec(self, name, path=None, target=None):
            if name.split(".")[0] in ("moderngl", "glcontext"):
                raise ImportError(f"No module named {name!r} (blocked by the test)")
    sys.meta_path.insert(0, Block())
""")


def test_reference_backend_renders_without_moderngl():
    script = BLOCK_MODERNGL + textwrap.dedent("""
        import glshade as gs
        scene = gs.Scene(meshes=[gs.icosphere(2)], lights=[gs.PointLight((2, 2, 4))])
        frame = gs.render(scene, "phong", (48, 40), backend="reference")
        assert frame.color.shape == (40, 48, 3) and frame.mask.sum() > 300, frame.mask.sum()
        assert "moderngl" not in sys.modules and "glshade.gl" not in sys.modules
        try:
            gs.Renderer(size=(8, 8))
        except gs.EGLError as exc:
            print("GL:", exc)
        else:
            raise SystemExit("Renderer was created without moderngl")
    """)
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "step 'import moderngl' failed" in result.stdout
    assert "pip install moderngl" in result.stdout


def test_import_glshade_loads_nothing_heavy_and_the_functions_stay_functions():
    """Issue 13: ``import glshade`` loads neither NumPy nor trimesh (about 15 ms instead of
    120-200); a mesh from arrays renders with cull="auto" without trimesh; importing the
    ``pixeldiff`` / ``oneshot`` submodules leaves ``gs.diff`` / ``gs.render`` the functions
    (the modules are named apart from the functions, so nothing swaps the package's class)."""
    script = textwrap.dedent("""
        import sys, types
        import glshade as gs
        heavy = [m for m in ("numpy", "trimesh", "moderngl", "PIL") if m in sys.modules]
        assert not heavy, heavy
        import numpy as np
        import glshade.oneshot, glshade.pixeldiff
        from glshade.pixeldiff import DiffReport
        assert isinstance(gs.diff, types.FunctionType)
        assert gs.diff.__module__ == "glshade.pixeldiff"
        assert isinstance(gs.render, types.FunctionType)
        assert type(sys.modules["glshade"]) is types.ModuleType   # no class swapped in
        t = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
        mesh = gs.Mesh(t, [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])
        frame = gs.render(gs.Scene(meshes=[mesh], lights=[gs.PointLight((2, 2, 4))]), "phong",
                          (16, 16), backend="reference")
        assert mesh.is_closed and frame.culling == ("back",), frame.culling
        assert "trimesh" not in sys.modules
    """)
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr

"""Warnings at the caller: every RenderWarning and MeshWarning points at the user's line (the
first frame outside glshade), whichever backend or loader raised it, and the CLI prints
each once with the prefix every glshade message has."""
import warnings

import numpy as np
import pytest
import trimesh

import glshade as gs
from glshade.cli.main import main
from glshade.plan.draws import DepthWarning

UNLIT = gs.Scene(meshes=[gs.icosphere(1)])


def caught(call):
    """(category, filename) of each glshade warning ``call()`` raises."""
    with warnings.catch_warnings(record=True) as got:
        warnings.simplefilter("always")
        call()
    return [(w.category, w.filename) for w in got
            if issubclass(w.category, (gs.RenderWarning, gs.MeshWarning))]


def _degenerate_mesh():
    return gs.Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 2, 2]], [[0, 1, 2], [3, 3, 3]])


def _loaded_mesh(tmp_path):
    (tmp_path / "a.obj").write_text("mtllib missing.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    return gs.load_mesh(tmp_path / "a.obj")


CASES = {
    "gl render": lambda tmp: gs.render(UNLIT, size=16),
    "reference render": lambda tmp: gs.render(UNLIT, size=16, backend="reference"),
    "renderer": lambda tmp: gs.Renderer(size=16).render(UNLIT),
    "empty frame": lambda tmp: gs.render_reference(
        UNLIT.replace(camera=gs.Camera(eye=(0, 0, -3), target=(0, 0, -6))), size=16),
    "cull": lambda tmp: gs.render_reference(
        gs.Scene(meshes=[gs.plane()], lights=[gs.DirectionalLight()]), size=16, cull="back"),
    "depth": lambda tmp: gs.render_reference(
        UNLIT.replace(camera=gs.Camera(near=1e-7, far=1e7)), size=16),
    "mesh": lambda tmp: _degenerate_mesh(),
    "mesh file": _loaded_mesh,
}


@pytest.mark.parametrize("name", list(CASES))
def test_each_warning_points_at_the_line_that_called_glshade(name, tmp_path):
    got = caught(lambda: CASES[name](tmp_path))
    assert got, f"{name}: no warning"
    assert {filename for _, filename in got} == {__file__}, got
    if name == "depth":
        assert DepthWarning in {category for category, _ in got}


def test_the_line_number_is_the_callers():
    with warnings.catch_warnings(record=True) as got:
        warnings.simplefilter("always")
        gs.render(UNLIT, size=8, backend="reference"); line = _line()  # noqa: E702  # one line: its number is the test
    assert [w.lineno for w in got] == [line]


def _line() -> int:
    import inspect

    return inspect.currentframe().f_back.f_lineno


def test_the_cli_prints_each_warning_once(tmp_path, capsys):
    trimesh.creation.box().export(tmp_path / "box.stl")
    scene = tmp_path / "s.toml"
    scene.write_text('[[meshes]]\nfile = "box.stl"\n')
    assert main(["render", str(scene), "--size", "16", "--turntable", "3",
                 "-o", str(tmp_path / "t.gif")]) == 0
    err = [line for line in capsys.readouterr().err.splitlines() if "glshade:" in line]
    assert len(err) == 1 and err[0].startswith("glshade: warning: the scene has no lights"), err


def _brdf(*argv):
    from glshade.brdf.command import main as brdf_main

    return brdf_main(list(argv))


@pytest.mark.parametrize("argv", [
    ["render", "nosuch.toml", "--size", "0"],           # argparse, in a subcommand
    ["render", "nosuch.toml"],                          # a missing file
    ["compare", "--repeats", "x"],
    ["brdf", "plot", "nosuch"],                         # a tool's own parser and errors
    ["brdf", "plot", "lambert", "--frob"],
    ["brdf", "plot", "cook-torrance", "--param", "m=0"],
    ["brdf", "simulate", "v-grooves", "--param", "m=0", "-o", "x.npz"],
    ["batch", "nosuch.jsonl"],
    ["advise"],                                         # the tools with parsers of their own
    ["stress", "--frob"],
    ["bench", "speed", "--frob"],
    ["bench", "many-lights", "--frob"],
])
def test_one_error_prefix_for_every_command(argv, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    try:
        code = main(argv)
    except SystemExit as exc:                           # argparse's exit
        code = exc.code
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and err[0].startswith("glshade: error: "), err
    assert not list(tmp_path.iterdir())


def test_degenerate_normals_are_numbered_as_in_the_file():
    """A crease split renumbers vertices; the warning numbers them as given."""
    tetra = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    faces = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
    positions = tetra + [[5, 5, 5], [6, 6, 6]]
    with warnings.catch_warnings(record=True) as got:
        warnings.simplefilter("always")
        mesh = gs.Mesh(positions, faces + [[4, 5, 4]], crease_angle=30)
    assert len(mesh.positions) > len(positions)         # split at every edge of the tetra
    zero = [str(w.message) for w in got if "vertex normals have zero length" in str(w.message)]
    assert zero == ["mesh: 2 vertex normals have zero length (first: 4, 5); they light as if "
                    "unlit (ambient and emissive only)"], zero
    assert np.all(mesh.normals[mesh.faces[-1]] == 0)

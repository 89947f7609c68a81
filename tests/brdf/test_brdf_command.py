"""`glshade brdf simulate SURFACE ... -o F`, `glshade brdf plot F`, and scene files whose
material names a BRDF file (a simulated .npz or a MERL .binary)."""
import subprocess
import sys

import numpy as np
import pytest

import glshade as gs
from glshade.brdf import gonio, models, write_merl
from glshade.brdf.command import main
from glshade.brdf.merl import tabulate
from glshade.io.brdffile import load_brdf_table
from glshade.io.scenefile import load_scene


def test_simulate_writes_a_reproducible_file(tmp_path, capsys):
    args = ["simulate", "v-grooves", "--param", "m=0.4", "--order", "4", "--rays", "20000",
            "--quiet", "--seed", "3"]
    assert main(args + ["-o", str(tmp_path / "a.npz")]) == 0
    line = capsys.readouterr().out
    assert "v-grooves L=4 rays=20000 seed=3" in line and "rays/s" in line
    assert main(args + ["-o", str(tmp_path / "b.npz")]) == 0
    a, b = (gonio.GonioResult.load(tmp_path / n) for n in ("a.npz", "b.npz"))
    assert np.array_equal(a.C, b.C) and a.L == 4 and a.params["m"] == 0.4
    assert main(args[:-1] + ["4", "-o", str(tmp_path / "c.npz")]) == 0
    assert not np.array_equal(a.C, gonio.GonioResult.load(tmp_path / "c.npz").C)
    table = load_brdf_table(tmp_path / "a.npz")        # the bake travels in the file
    assert table.shape == gonio.GONIO_TABLE_SHAPE and table.name == "simulated v-grooves"


@pytest.mark.parametrize("args, words", [
    (["simulate", "v-grooves", "-o", "x.txt"], "must be a .npz"),
    (["simulate", "v-grooves", "--param", "q=1", "-o", "x.npz"], "unknown parameter 'q'"),
    (["simulate", "v-grooves", "--param", "m=-1", "-o", "x.npz"], "m: must be >= 0.001"),
    (["plot", "no-such-thing"], "neither a model"),
])
def test_bad_arguments_exit_2_with_one_line(tmp_path, capsys, monkeypatch, args, words):
    monkeypatch.chdir(tmp_path)
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert words in err and err.startswith("glshade: error: ") and "\n" not in err
    assert not (tmp_path / "x.npz").exists()


def test_plot_of_files(tmp_path):
    sim = gonio.simulate(gs_geometry(), L=4, rays=20000, seed=1)
    sim.save(tmp_path / "lambert.npz")
    (tmp_path / "run").mkdir()
    write_merl(tmp_path / "ct.binary", tabulate(lambda wi, wo: models.cook_torrance(wi, wo,
                                                                                    m=0.4)))
    out = subprocess.run([sys.executable, "-m", "glshade", "brdf", "plot",
                          str(tmp_path / "lambert.npz")], capture_output=True, text=True,
                         cwd=tmp_path / "run")
    assert out.returncode == 0, out.stderr
    # the default name is brdf-STEM.png in the current folder, as for a model
    assert (tmp_path / "run" / "brdf-lambert.png").stat().st_size > 10_000
    assert not (tmp_path / "lambert.png").exists()
    assert main(["plot", str(tmp_path / "ct.binary"), "-o", str(tmp_path / "m.png")]) == 0
    assert (tmp_path / "m.png").stat().st_size > 10_000


def gs_geometry():
    from glshade.brdf.micro import LambertPlane
    return LambertPlane(0.6)


SCENE = """
[camera]
eye = [0, 0, 4]
[[meshes]]
primitive = "icosphere"
subdivisions = 2
material = {{ ambient = 0.1, brdf = "{name}" }}
[[lights]]
kind = "directional"
direction = [0, 0, -1]
"""


def test_scene_file_names_a_brdf_file(tmp_path):
    gonio.simulate(gs_geometry(), L=4, rays=20000, seed=1).save(tmp_path / "sim.npz")
    write_merl(tmp_path / "m.binary", tabulate(lambda wi, wo: models.lambert(wi, wo, kd=0.5)))
    for name in ("sim.npz", "m.binary"):
        (tmp_path / "s.toml").write_text(SCENE.format(name=name))
        scene = load_scene(tmp_path / "s.toml").scene
        table = scene.meshes[0].material.brdf
        assert isinstance(table, gs.BrdfTable)
        frame = gs.render_reference(scene, "phong", (32, 32))
        assert frame.keys[0].brdf_table and frame.color[16, 16].max() > 0.3
    (tmp_path / "s.toml").write_text(SCENE.format(name="missing.binary"))
    with pytest.raises(gs.SceneError, match=r"meshes\[0\]\.material\.brdf: no such file"):
        load_scene(tmp_path / "s.toml")
    (tmp_path / "bad.binary").write_bytes(b"\0" * 40)
    (tmp_path / "s.toml").write_text(SCENE.format(name="bad.binary"))
    with pytest.raises(gs.SceneError, match=r"material\.brdf: .*bad\.binary.*MERL"):
        load_scene(tmp_path / "s.toml")
    np.savez(tmp_path / "other.npz", x=np.zeros(3))
    (tmp_path / "s.toml").write_text(SCENE.format(name="other.npz"))
    with pytest.raises(gs.SceneError, match="no 'table' array"):
        load_scene(tmp_path / "s.toml")


def test_an_anisotropic_simulation_named_in_a_scene_file_says_it_is_averaged(tmp_path):
    """Scene files carry no tangents: brushed metal renders as its azimuthal average, and the
    load says so (an isotropic simulation loads silently: the negative control)."""
    import warnings

    from glshade.brdf.micro import BrushedMetal

    gonio.simulate(BrushedMetal(), L=4, rays=4000, seed=2).save(tmp_path / "brushed.npz")
    (tmp_path / "s.toml").write_text(SCENE.format(name="brushed.npz"))
    with pytest.warns(gs.RenderWarning, match=r"brushed\.npz: brushed-metal is anisotropic, "
                      r"but a scene file renders its azimuthal average .*with_tangents"):
        table = load_scene(tmp_path / "s.toml").scene.meshes[0].material.brdf
    assert isinstance(table, gs.BrdfTable)
    gonio.simulate(gs_geometry(), L=4, rays=4000, seed=1).save(tmp_path / "sim.npz")
    (tmp_path / "s.toml").write_text(SCENE.format(name="sim.npz"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        load_scene(tmp_path / "s.toml")

"""BRDF parameters follow one rule wherever they are given: ``Material``, ``glshade brdf plot
--param`` and ``glshade brdf simulate --param`` refuse the same values with the same message
(``brdf plot cook-torrance --param m=0`` used to exit 0 with an empty lobe)."""
import pytest

import glshade as gs
from glshade.brdf.command import main
from glshade.brdf.micro import make_geometry
from glshade.model.material import ROUGHNESS_MIN


def _error(capsys, argv) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("glshade: error: "), err
    return err[0].removeprefix("glshade: error: ")


@pytest.mark.parametrize("value", ["0", "-0.2", "nan", "inf", "0.0009"])
def test_roughness_is_refused_alike_in_plot_simulate_and_material(tmp_path, capsys,
                                                                   monkeypatch, value):
    monkeypatch.chdir(tmp_path)
    plot = _error(capsys, ["plot", "cook-torrance", "--param", f"m={value}"])
    for surface in ("v-grooves", "beckmann-microsurface"):
        simulate = _error(capsys, ["simulate", surface, "--param", f"m={value}", "-o", "x.npz"])
        assert simulate == plot
    with pytest.raises(gs.SceneError) as exc:
        gs.Material(roughness=float(value))
    material = str(exc.value)                       # "roughness: ..." where plot says "m: ..."
    assert material.split(" (the ")[0].split(":", 1)[1] == plot.split(" (the ")[0].split(":", 1)[1]
    assert plot.startswith("m: ") and "the Beckmann rms slope" in plot
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("argv, field", [
    (["plot", "phong", "--param", "ns=-1"], "ns: must be >= 0, got -1"),
    (["plot", "cook-torrance", "--param", "ior=1"], "ior: must be > 1, got 1"),
    (["plot", "lambert", "--param", "kd=-0.5"], "kd: must be >= 0, got -0.5"),
    (["plot", "cook-torrance", "--param", "m=rough"], "m: expected a number, got 'rough'"),
])
def test_the_other_parameters_follow_materials_rules(tmp_path, capsys, monkeypatch, argv,
                                                     field):
    monkeypatch.chdir(tmp_path)
    assert _error(capsys, argv).startswith(field)
    with pytest.raises(gs.SceneError, match="must be > 1"):
        gs.Material(ior=1)
    with pytest.raises(gs.SceneError, match="shininess: must be >= 0"):
        gs.Material(shininess=-1)


def test_the_smallest_roughness_is_accepted_everywhere():
    assert gs.Material(roughness=ROUGHNESS_MIN).roughness == ROUGHNESS_MIN
    assert make_geometry("v-grooves", m=ROUGHNESS_MIN).m == ROUGHNESS_MIN
